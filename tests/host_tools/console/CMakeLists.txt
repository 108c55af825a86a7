# The console: what the page may send, what it is shown; then the program with the firmware over
# DDS (loopback, private network namespace when root) and a page in headless Chromium.
find_package(nlohmann_json 3 REQUIRED)
bimanual_add_test(test_console SOURCES page_protocol_test.cpp scene_test.cpp access_test.cpp
  LIBS bimanual_host_console nlohmann_json::nlohmann_json)

# The door: the token before any telemetry, one controlling page, the credential file.
add_test(NAME console_door
  COMMAND ${BIMANUAL_NETNS_RUN} /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/console_door.py
          --console $<TARGET_FILE:bimanual_console>
          --scenario ${PROJECT_SOURCE_DIR}/config/scenarios/box_translation.yaml --domain 178)
set_tests_properties(console_door PROPERTIES LABELS "dds;console" TIMEOUT 120)

add_test(NAME console_live
  COMMAND ${BIMANUAL_NETNS_RUN} /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/console_live.py
          --fw $<TARGET_FILE:bimanual_fw> --console $<TARGET_FILE:bimanual_console>
          --scenario ${PROJECT_SOURCE_DIR}/config/scenarios/box_translation.yaml --domain 174)
# Serial: Chromium's software rendering takes both cores, which would starve timing-sensitive tests.
set_tests_properties(console_live PROPERTIES LABELS "dds;console" TIMEOUT 180 RUN_SERIAL TRUE)
