bimanual_add_test(test_cli_values SOURCES values_test.cpp LIBS bimanual_firmware_cli)
bimanual_add_test(test_cli_args SOURCES args_test.cpp LIBS bimanual_firmware_cli)

# Every executable run with bad flags (exit 2, the flag and why, its usage) and --help.
set(BIMANUAL_CLI_TOOLS bimanual_fw bimanual_model bimanual_teleop bimanual_can_emulator
  bimanual_station bimanual_record bimanual_can_decode bimanual_latency bimanual_console)
bimanual_add_test(test_cli_every_tool SOURCES every_tool_test.cpp)
foreach(tool ${BIMANUAL_CLI_TOOLS})
  string(TOUPPER ${tool} macro)
  string(REPLACE "BIMANUAL_" "" macro ${macro})
  target_compile_definitions(test_cli_every_tool PRIVATE BIMANUAL_${macro}="$<TARGET_FILE:${tool}>")
endforeach()
add_dependencies(test_cli_every_tool ${BIMANUAL_CLI_TOOLS})
