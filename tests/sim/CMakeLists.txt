# Simulation (ODE backends): physics, agreement with the controller's model, grasp, scripts.
set(_sim_libs bimanual_sim_hal bimanual_control bimanual_urdf)
bimanual_add_test(test_sim_world SOURCES world_test.cpp LIBS ${_sim_libs} LABELS sim)
foreach(_t grasp scripts stack)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_t}_test.cpp)
    bimanual_add_test(test_sim_${_t} SOURCES ${_t}_test.cpp LIBS ${_sim_libs} LABELS sim)
  endif()
endforeach()
# The connector-insertion scenario's pin and socket, as the scenario loader builds them.
bimanual_add_test(test_sim_socket SOURCES socket_test.cpp
  LIBS ${_sim_libs} bimanual_sim_backend LABELS sim)
