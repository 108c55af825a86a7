# bimanual_teleop (separate process) against the controller's command subscriber, over DDS in a
# private network namespace when root.
bimanual_add_test(test_teleop_process SOURCES teleop_process_test.cpp LIBS bimanual_firmware_telemetry
  RUNNER ${BIMANUAL_NETNS_RUN} LABELS firmware dds TIMEOUT 300)
target_compile_definitions(test_teleop_process PRIVATE
  BIMANUAL_TELEOP_EXE="$<TARGET_FILE:bimanual_teleop>")
add_dependencies(test_teleop_process bimanual_teleop)
