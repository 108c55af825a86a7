# bimanual_fw: the main program: its command line (options.cpp), then the run.
add_executable(bimanual_fw bimanual_fw.cpp options.cpp)
target_link_libraries(bimanual_fw PRIVATE bimanual_firmware_run bimanual_firmware_report
  bimanual_firmware_telemetry bimanual_firmware_config bimanual_firmware_rt
  bimanual_firmware_alloc_probe bimanual_firmware_cli bimanual_warnings)
install(TARGETS bimanual_fw RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Where the README's commands find it: build/<preset>/firmware/bimanual_fw.
set_target_properties(bimanual_fw PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/firmware)
