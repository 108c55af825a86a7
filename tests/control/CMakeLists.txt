foreach(part math model qp seiko fic admittance urdf)
  add_subdirectory(${part})
endforeach()
