# The whole pipeline in closed loop on the ODE arms (simulated seconds: label "scenario", not
# "unit", like the scenario tests; the sanitizer preset leaves it to the dev preset).
add_executable(test_closed_loop closed_loop_test.cpp)
target_link_libraries(test_closed_loop PRIVATE bimanual_test_support bimanual_firmware_run bimanual_control_urdf)
add_test(NAME test_closed_loop COMMAND test_closed_loop)
set_tests_properties(test_closed_loop PROPERTIES LABELS "scenario;closedloop" TIMEOUT 900)
# The connector-insertion socket as the sim backend builds it from a scenario's socket key.
bimanual_add_test(test_sim_socket SOURCES socket_test.cpp LIBS bimanual_firmware_run bimanual_control_urdf
  LABELS sim)
