# bimanual_fw's command line, run as a user runs it: each bad flag is refused, naming it.
bimanual_add_test(test_fw_options SOURCES options_test.cpp)
target_compile_definitions(test_fw_options PRIVATE BIMANUAL_FW="$<TARGET_FILE:bimanual_fw>")
add_dependencies(test_fw_options bimanual_fw)
