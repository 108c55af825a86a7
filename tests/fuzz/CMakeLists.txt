# The libFuzzer targets: one per door that takes outside input (docs/fuzzing.md). Built only by the
# fuzz preset (clang; every library with -fsanitize=fuzzer-no-link,address,undefined, the targets
# linked with -fsanitize=fuzzer). Each target has a short run as a test (label fuzz) on its seeds:
# tests/fuzz/corpus/<name>/ (bad inputs from the tests and every regression input, kept here) and
# the shipped files of its format; tests/fuzz/dict/<format>.dict where the format has keywords.
# build/fuzz/fuzzers.txt lists them for tests/fuzz/run_fuzz.sh (the long measurement runs).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "BIMANUAL_BUILD_FUZZERS needs clang: cmake --preset fuzz")
endif()
set(BIMANUAL_FUZZ_SECONDS 4 CACHE STRING "Seconds of each fuzz target's run as a test")
add_custom_target(bimanual_fuzzers)
set(run_fuzz ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh)
set(manifest ${CMAKE_BINARY_DIR}/fuzzers.txt)

# bimanual_fuzzer(NAME SOURCE file LIBS libs... [DOOR n] [SEEDS folders...] [DICT name]
#                 [MAX_LEN bytes]): fuzz_NAME, its test and its line in fuzzers.txt
# (name|binary|dictionary|max_len|seed,folders).
function(bimanual_fuzzer name)
  cmake_parse_arguments(F "" "SOURCE;DOOR;DICT;MAX_LEN" "LIBS;SEEDS" ${ARGN})
  add_executable(fuzz_${name} ${F_SOURCE})
  target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS} bimanual_warnings)
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(fuzz_${name} PRIVATE BIMANUAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(DEFINED F_DOOR)
    target_compile_definitions(fuzz_${name} PRIVATE BIMANUAL_FUZZ_DOOR=${F_DOOR})
  endif()
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(bimanual_fuzzers fuzz_${name})
  set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  foreach(s IN LISTS F_SEEDS)
    list(APPEND seeds ${PROJECT_SOURCE_DIR}/${s})
  endforeach()
  string(JOIN "," seeds ${seeds})
  set(dict "")
  if(F_DICT)
    set(dict ${CMAKE_CURRENT_SOURCE_DIR}/dict/${F_DICT}.dict)
  endif()
  if(NOT F_MAX_LEN)
    set(F_MAX_LEN 16384)
  endif()
  set_property(GLOBAL APPEND PROPERTY BIMANUAL_FUZZERS
    "${name}|$<TARGET_FILE:fuzz_${name}>|${dict}|${F_MAX_LEN}|${seeds}")
  add_test(NAME fuzz_${name}
    COMMAND ${run_fuzz} --manifest ${manifest} --seconds ${BIMANUAL_FUZZ_SECONDS} ${name})
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 300)
endfunction()

# CAN frame decoders (hal/can/codec): fixed-size frames.
set(can_kinds arm_command arm_state_kinematics arm_state_dynamics haptic_command haptic_state)
foreach(kind IN LISTS can_kinds)
  list(FIND can_kinds ${kind} index)
  math(EXPR door "${index} + 1")
  bimanual_fuzzer(can_${kind} SOURCE fuzz_can_decoder.cpp DOOR ${door} MAX_LEN 80
    LIBS bimanual_hal_can_codec)
endforeach()

# The YAML configuration: each file of a run as the loaders read it (firmware/config).
set(config_doors system seiko fic operator sim scenario)
foreach(door_name IN LISTS config_doors)
  list(FIND config_doors ${door_name} index)
  math(EXPR door "${index} + 1")
  set(seeds config)
  if(door_name STREQUAL "scenario")
    set(seeds config/scenarios)
  endif()
  bimanual_fuzzer(config_${door_name} SOURCE fuzz_config.cpp DOOR ${door} SEEDS ${seeds}
    DICT config LIBS bimanual_firmware_config bimanual_firmware_run bimanual_control_urdf)
endforeach()

# The operator scripts (sim_hal/world): remote (.op) and local (.local).
bimanual_fuzzer(script_remote SOURCE fuzz_script.cpp DOOR 1 SEEDS config/scenarios DICT script
  LIBS bimanual_sim_world)
bimanual_fuzzer(script_local SOURCE fuzz_script.cpp DOOR 2 SEEDS config/scenarios DICT script
  LIBS bimanual_sim_world)

# Robot descriptions (control/urdf: urdfdom, then the project's checks).
bimanual_fuzzer(urdf SOURCE fuzz_urdf.cpp SEEDS robots tests/data/urdf DICT urdf MAX_LEN 65536
  LIBS bimanual_control_urdf)

# QP files (host_tools/qp_file).
bimanual_fuzzer(qp_file SOURCE fuzz_qp_file.cpp SEEDS tests/data/qp DICT qp_file LIBS bimanual_host_qp_file)

# DDS samples the controller takes: operator commands and remote haptic device states.
bimanual_fuzzer(dds_command SOURCE fuzz_dds_command.cpp MAX_LEN 4096
  LIBS bimanual_firmware_telemetry)
bimanual_fuzzer(dds_remote_device SOURCE fuzz_dds_remote_device.cpp MAX_LEN 4096
  LIBS bimanual_firmware_telemetry)

# The command line every executable parses (firmware/cli, the DDS flags of firmware/telemetry).
bimanual_fuzzer(cli_args SOURCE fuzz_cli_args.cpp DICT cli_args MAX_LEN 1024
  LIBS bimanual_firmware_cli bimanual_firmware_telemetry)

# The operator console's WebSocket messages (host_tools/console).
bimanual_fuzzer(console_message SOURCE fuzz_console_message.cpp DICT console MAX_LEN 4200
  LIBS bimanual_host_console)

get_property(lines GLOBAL PROPERTY BIMANUAL_FUZZERS)
string(JOIN "\n" lines ${lines})
file(GENERATE OUTPUT ${manifest} CONTENT "${lines}\n")
