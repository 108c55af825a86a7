# The loop core. Every test here links bimanual_firmware_loop and nothing else of the firmware (no
# DDS, yaml-cpp, ODE; test_loop_faults adds only the init-time URDF loader), so a loop core that
# called into one of them would fail to link here: the loop core stands on its own.
bimanual_add_test(test_state_machine SOURCES state_machine_test.cpp LIBS bimanual_firmware_loop)
bimanual_add_test(test_spsc_ring SOURCES spsc_ring_test.cpp LIBS bimanual_firmware_loop LABELS firmware)
bimanual_add_test(test_command_validation SOURCES commands_validation_test.cpp LIBS bimanual_firmware_loop
  LABELS firmware)
bimanual_add_test(test_telemetry_events SOURCES telemetry_events_test.cpp LIBS bimanual_firmware_loop
  LABELS firmware)
bimanual_add_test(test_loop_faults SOURCES fault_test.cpp LIBS bimanual_firmware_loop bimanual_control_urdf)

# The loop core's build refuses DDS, yaml-cpp, ODE, URDF, JSON and file streams (the check is armed).
add_test(NAME loop_core_refuses_forbidden_includes
  COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER}
    "-DINCLUDES=$<JOIN:$<TARGET_PROPERTY:bimanual_firmware_loop,INCLUDE_DIRECTORIES>,|>"
    "-DHEADERS=dds/dds.h|yaml-cpp/yaml.h|ode/ode.h|urdf_parser/urdf_parser.h|nlohmann/json.hpp|fstream"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/forbidden_include_check.cmake)
set_tests_properties(loop_core_refuses_forbidden_includes PROPERTIES LABELS "unit;firmware")
