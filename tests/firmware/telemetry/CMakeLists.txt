# DDS tests run through netns_run.sh: inside a private network namespace (lo only) when root.

# Peers for the separate-process tests.
add_executable(telemetry_test_publisher telemetry_test_publisher.cpp)
target_link_libraries(telemetry_test_publisher PRIVATE bimanual_firmware_telemetry)
add_executable(telemetry_stall_peer telemetry_stall_peer.cpp)
target_link_libraries(telemetry_stall_peer PRIVATE bimanual_firmware_telemetry)

bimanual_add_test(test_telemetry_dds SOURCES telemetry_dds_test.cpp LIBS bimanual_firmware_telemetry
  RUNNER ${BIMANUAL_NETNS_RUN} LABELS firmware dds TIMEOUT 300)

# DDS Security's start-up checks on the files toolchain/security.sh makes (openssl).
bimanual_add_test(test_dds_security SOURCES dds_security_test.cpp security_monitor_test.cpp
  LIBS bimanual_firmware_telemetry
  RUNNER ${BIMANUAL_NETNS_RUN} LABELS firmware dds TIMEOUT 300)

# Who may move the robot, between two network namespaces joined by a veth pair (the test makes
# them; root): the secured firmware, unsecured, foreign and observer stations, start-up refusals.
add_test(NAME dds_secure_commands
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/secure_commands.py
          --fw $<TARGET_FILE:bimanual_fw> --teleop $<TARGET_FILE:bimanual_teleop>
          --record $<TARGET_FILE:bimanual_record>
          --scenario ${PROJECT_SOURCE_DIR}/config/scenarios/box_translation.yaml
          --security-sh ${PROJECT_SOURCE_DIR}/toolchain/security.sh)
# The firmware in real time: alone (beside other tests it misses deadlines on two cores).
set_tests_properties(dds_secure_commands PROPERTIES LABELS "firmware;dds;security" TIMEOUT 180
  RUN_SERIAL TRUE)

find_program(BIMANUAL_DDSPERF ddsperf)
if(NOT BIMANUAL_DDSPERF)
  # The test then fails loudly (it never skips): install cyclonedds-tools.
  set(BIMANUAL_DDSPERF /usr/bin/ddsperf)
endif()
bimanual_add_test(test_telemetry_processes SOURCES telemetry_process_test.cpp
  RUNNER ${BIMANUAL_NETNS_RUN} LABELS firmware dds TIMEOUT 300)
target_compile_definitions(test_telemetry_processes PRIVATE
  BIMANUAL_RECORD_EXE="$<TARGET_FILE:bimanual_record>"
  TELEMETRY_TEST_PUBLISHER_EXE="$<TARGET_FILE:telemetry_test_publisher>"
  TELEMETRY_STALL_PEER_EXE="$<TARGET_FILE:telemetry_stall_peer>"
  DDSPERF_EXE="${BIMANUAL_DDSPERF}")
add_dependencies(test_telemetry_processes bimanual_record telemetry_test_publisher
  telemetry_stall_peer)
