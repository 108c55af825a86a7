# bimanual_teleop: operator commands (mode, reset, targets) from a terminal over DDS.
add_executable(bimanual_teleop bimanual_teleop.cpp)
target_link_libraries(bimanual_teleop PRIVATE bimanual_firmware_telemetry bimanual_firmware_cli
  bimanual_warnings)
install(TARGETS bimanual_teleop RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
