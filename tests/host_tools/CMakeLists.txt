foreach(tool campaign can_decode console model qp_file station teleop plot)
  add_subdirectory(${tool})
endforeach()
