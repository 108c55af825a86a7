# bimanual_can_decode: decodes the project's CAN FD frames from candump -l logs.
add_executable(bimanual_can_decode bimanual_can_decode.cpp)
target_link_libraries(bimanual_can_decode PRIVATE bimanual_hal_can_codec bimanual_firmware_cli
  bimanual_warnings)
install(TARGETS bimanual_can_decode RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
