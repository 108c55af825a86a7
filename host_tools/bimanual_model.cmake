# bimanual_model: loads a serial 7-DoF URDF and prints FK, Jacobians, gravity and M(q) as JSON.
add_executable(bimanual_model ${CMAKE_CURRENT_LIST_DIR}/bimanual_model.cpp)
target_link_libraries(bimanual_model PRIVATE bimanual_urdf bimanual_control bimanual_warnings)
install(TARGETS bimanual_model RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
