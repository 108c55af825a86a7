# bimanual_model: loads a serial 7-DoF URDF and prints FK, Jacobians, gravity and M(q) as JSON.
add_executable(bimanual_model bimanual_model.cpp)
target_link_libraries(bimanual_model PRIVATE bimanual_control_urdf bimanual_control_model
  bimanual_firmware_cli bimanual_warnings)
install(TARGETS bimanual_model RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
