# hal/can: the CAN FD protocol (docs/can_protocol.md) in four parts, each its own target.
add_subdirectory(codec)      # frames <-> values: bimanual_hal_can_codec
add_subdirectory(transport)  # SocketCAN and in-process buses: bimanual_hal_can_transport
add_subdirectory(host)       # CanArm / CanHaptic, the HAL drivers: bimanual_hal_can_host
add_subdirectory(device)     # the device side and the fault injector: bimanual_hal_can_device
