# Whole-system scenario tests: bimanual_fw runs a shipped scenario in --fast mode on the ODE
# backend, and the test asserts the outcome from its summary JSON. Labelled "scenario" (not
# "unit"): they run the real program for simulated tens of seconds, so the sanitizer preset,
# which runs the unit label, leaves them to the dev preset.
find_package(nlohmann_json 3 REQUIRED)
bimanual_add_test(test_scenarios SOURCES scenario_test.cpp assembly_test.cpp insertion_test.cpp
  LIBS nlohmann_json::nlohmann_json NOT_UNIT LABELS scenario TIMEOUT 1200)
target_compile_definitions(test_scenarios PRIVATE
  BIMANUAL_FW="$<TARGET_FILE:bimanual_fw>"
  BIMANUAL_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/config/scenarios")
add_dependencies(test_scenarios bimanual_fw)

# The firmware's telemetry received by a separate-process recorder over DDS (loopback, private
# network namespace when root).
add_test(NAME dds_fw_telemetry_record
  COMMAND ${BIMANUAL_NETNS_RUN} ${CMAKE_CURRENT_SOURCE_DIR}/fw_telemetry_record.sh
          $<TARGET_FILE:bimanual_fw> $<TARGET_FILE:bimanual_record>
          ${PROJECT_SOURCE_DIR}/config/scenarios/box_translation.yaml 173)
# Real time at 1 kHz on a two-core machine: alone, or a parallel build's load misses deadlines.
set_tests_properties(dds_fw_telemetry_record PROPERTIES LABELS "scenario;dds" TIMEOUT 120
  RUN_SERIAL TRUE)

# The one command that regenerates every figure (toolchain/figures.sh), on every shipped scenario.
add_test(NAME figures_script
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/figures_test.sh ${PROJECT_SOURCE_DIR}
          $<TARGET_FILE:bimanual_fw>)
set_tests_properties(figures_script PROPERTIES LABELS "scenario" TIMEOUT 600)

# A station's object targets move the object, between processes: bimanual_fw (real time, --dds),
# bimanual_teleop sending them, bimanual_record writing the telemetry checked.
add_test(NAME dds_station_targets
  COMMAND ${BIMANUAL_NETNS_RUN} /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/station_targets.py
          --fw $<TARGET_FILE:bimanual_fw> --teleop $<TARGET_FILE:bimanual_teleop>
          --record $<TARGET_FILE:bimanual_record>
          --scenario ${PROJECT_SOURCE_DIR}/config/scenarios/box_translation.yaml --domain 176)
# The firmware in real time as well: alone (beside other tests it missed deadlines on two cores).
set_tests_properties(dds_station_targets PROPERTIES LABELS "scenario;dds" TIMEOUT 120
  RUN_SERIAL TRUE)
