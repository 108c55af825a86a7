foreach(tool can_decode model qp_file teleop plot)
  add_subdirectory(${tool})
endforeach()
