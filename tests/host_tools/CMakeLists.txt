foreach(tool can_decode console model qp_file teleop plot)
  add_subdirectory(${tool})
endforeach()
