add_executable(test_teleop_process teleop_process_test.cpp)
target_link_libraries(test_teleop_process PRIVATE bimanual_test_support bimanual_firmware_telemetry)
add_test(NAME test_teleop_process COMMAND ${BIMANUAL_NETNS_RUN} $<TARGET_FILE:test_teleop_process>)
set_tests_properties(test_teleop_process PROPERTIES LABELS "unit;firmware;dds" TIMEOUT 300)
target_compile_definitions(test_teleop_process PRIVATE
  BIMANUAL_TELEOP_EXE="$<TARGET_FILE:bimanual_teleop>")
add_dependencies(test_teleop_process bimanual_teleop)
