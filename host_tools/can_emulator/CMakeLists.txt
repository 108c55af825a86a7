# bimanual_can_emulator: device side of the CAN FD protocol on SocketCAN, with fault injection,
# and the ODE plant mode (the scenario's world behind all four devices).
add_executable(bimanual_can_emulator bimanual_can_emulator.cpp can_ode_plant.cpp)
target_link_libraries(bimanual_can_emulator PRIVATE bimanual_hal_can_device bimanual_firmware_run
  bimanual_firmware_cli bimanual_warnings)
install(TARGETS bimanual_can_emulator RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
