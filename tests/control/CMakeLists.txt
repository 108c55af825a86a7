foreach(part math model qp seiko fic admittance operator urdf)
  add_subdirectory(${part})
endforeach()
