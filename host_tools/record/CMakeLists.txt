# bimanual_record: telemetry topics -> one CSV per topic (docs/telemetry.md).
add_executable(bimanual_record bimanual_record.cpp)
target_link_libraries(bimanual_record PRIVATE bimanual_firmware_telemetry bimanual_firmware_cli
  bimanual_warnings)
install(TARGETS bimanual_record RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
