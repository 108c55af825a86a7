# Firmware tests. Telemetry/commands tests are registered here; other parts of the firmware add
# their own fragments tests/firmware/<part>.cmake (globbed below).

bimanual_add_test(test_spsc_ring SOURCES spsc_ring_test.cpp LIBS bimanual_telemetry
  LABELS firmware)
bimanual_add_test(test_command_validation SOURCES commands_validation_test.cpp
  LIBS bimanual_telemetry LABELS firmware)
bimanual_add_test(test_telemetry_events SOURCES telemetry_events_test.cpp
  LIBS bimanual_telemetry bimanual_firmware_core LABELS firmware)

# DDS tests run through netns_run.sh: inside a private network namespace (lo only) when root.
set(BIMANUAL_NETNS_RUN ${CMAKE_CURRENT_SOURCE_DIR}/netns_run.sh)
function(bimanual_add_dds_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE bimanual_test_support ${T_LIBS})
  add_test(NAME ${name} COMMAND ${BIMANUAL_NETNS_RUN} $<TARGET_FILE:${name}>)
  set_tests_properties(${name} PROPERTIES LABELS "unit;firmware;dds" TIMEOUT 300)
endfunction()

# Peers for the separate-process tests.
add_executable(telemetry_test_publisher telemetry_test_publisher.cpp)
target_link_libraries(telemetry_test_publisher PRIVATE bimanual_telemetry)
add_executable(telemetry_stall_peer telemetry_stall_peer.cpp)
target_link_libraries(telemetry_stall_peer PRIVATE bimanual_telemetry)

bimanual_add_dds_test(test_telemetry_dds SOURCES telemetry_dds_test.cpp LIBS bimanual_telemetry)

find_program(BIMANUAL_DDSPERF ddsperf)
if(NOT BIMANUAL_DDSPERF)
  # The test then fails loudly (it never skips): install cyclonedds-tools.
  set(BIMANUAL_DDSPERF /usr/bin/ddsperf)
endif()
bimanual_add_dds_test(test_telemetry_processes SOURCES telemetry_process_test.cpp)
target_compile_definitions(test_telemetry_processes PRIVATE
  BIMANUAL_RECORD_EXE="$<TARGET_FILE:bimanual_record>"
  TELEMETRY_TEST_PUBLISHER_EXE="$<TARGET_FILE:telemetry_test_publisher>"
  TELEMETRY_STALL_PEER_EXE="$<TARGET_FILE:telemetry_stall_peer>"
  DDSPERF_EXE="${BIMANUAL_DDSPERF}")
add_dependencies(test_telemetry_processes bimanual_record telemetry_test_publisher
  telemetry_stall_peer)

bimanual_add_dds_test(test_teleop_process SOURCES teleop_process_test.cpp LIBS bimanual_telemetry)
target_compile_definitions(test_teleop_process PRIVATE
  BIMANUAL_TELEOP_EXE="$<TARGET_FILE:bimanual_teleop>")
add_dependencies(test_teleop_process bimanual_teleop)

# bimanual_plot on a CSV set made by bimanual_record's column layout (python3-matplotlib).
add_test(NAME test_bimanual_plot
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_test.py
          ${PROJECT_SOURCE_DIR}/host_tools/bimanual_plot.py)
set_tests_properties(test_bimanual_plot PROPERTIES LABELS "unit;firmware" TIMEOUT 120)

file(GLOB BIMANUAL_FIRMWARE_TEST_FRAGMENTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(fragment ${BIMANUAL_FIRMWARE_TEST_FRAGMENTS})
  include(${fragment})
endforeach()
