# bimanual_station (separate process) against the controller's remote-device link (this process),
# over DDS in a private network namespace when root.
find_package(nlohmann_json 3 REQUIRED)
bimanual_add_test(test_station_process SOURCES station_process_test.cpp
  LIBS bimanual_firmware_telemetry nlohmann_json::nlohmann_json
  RUNNER ${BIMANUAL_NETNS_RUN} LABELS firmware dds TIMEOUT 300)
target_compile_definitions(test_station_process PRIVATE
  BIMANUAL_STATION_EXE="$<TARGET_FILE:bimanual_station>")
add_dependencies(test_station_process bimanual_station)
