# The whole pipeline in closed loop on the ODE arms (simulated seconds: label "scenario", not
# "unit", like the scenario tests; the sanitizer preset leaves it to the dev preset).
bimanual_add_test(test_closed_loop SOURCES closed_loop_test.cpp
  LIBS bimanual_firmware_run bimanual_control_urdf NOT_UNIT LABELS scenario closedloop TIMEOUT 900)
# The connector-insertion socket as the sim backend builds it from a scenario's socket key.
bimanual_add_test(test_sim_socket SOURCES socket_test.cpp LIBS bimanual_firmware_run bimanual_control_urdf
  LABELS sim)
