bimanual_add_test(test_state_machine SOURCES state_machine_test.cpp LIBS bimanual_firmware_core)
bimanual_add_test(test_loop_support SOURCES loop_support_test.cpp LIBS bimanual_firmware_core)
bimanual_add_test(test_yaml_reader SOURCES yaml_reader_test.cpp LIBS bimanual_config)
bimanual_add_test(test_alloc_probe SOURCES alloc_probe_test.cpp LIBS Eigen3::Eigen Threads::Threads)
bimanual_add_test(test_loop_faults SOURCES fault_test.cpp LIBS bimanual_loop bimanual_urdf)
bimanual_add_test(test_system_config SOURCES system_config_test.cpp LIBS bimanual_loop)

# The whole pipeline in closed loop on the ODE arms (simulated seconds: label "scenario", not
# "unit", like the scenario tests; the sanitizer preset leaves it to the dev preset).
add_executable(test_closed_loop closed_loop_test.cpp)
target_link_libraries(test_closed_loop PRIVATE bimanual_test_support bimanual_sim_backend
  bimanual_urdf)
add_test(NAME test_closed_loop COMMAND test_closed_loop)
set_tests_properties(test_closed_loop PROPERTIES LABELS "scenario;closedloop" TIMEOUT 900)
