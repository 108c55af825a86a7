# bimanual_hal_can: the CAN FD protocol codecs, transports (SocketCAN, in-process loopback) and the
# CanArm / CanHaptic drivers implementing the HAL interfaces (docs/can_protocol.md).
# bimanual_hal_can_device: the device side of the protocol (plants, reactive devices) and the
# fault-injecting gremlin, for the emulator and the simulation.
add_library(bimanual_hal_can STATIC
  src/protocol.cpp
  src/transport.cpp
  src/loopback_transport.cpp
  src/socketcan_transport.cpp
  src/socketcan_hub.cpp
  src/can_arm.cpp
  src/can_haptic.cpp
  src/host_link.cpp)
add_library(bimanual::hal_can ALIAS bimanual_hal_can)
target_include_directories(bimanual_hal_can PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(bimanual_hal_can PUBLIC bimanual_hal PRIVATE bimanual_warnings)
set_target_properties(bimanual_hal_can PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(bimanual_hal_can_device STATIC src/device.cpp src/gremlin.cpp)
add_library(bimanual::hal_can_device ALIAS bimanual_hal_can_device)
target_link_libraries(bimanual_hal_can_device PUBLIC bimanual_hal_can PRIVATE bimanual_warnings)
set_target_properties(bimanual_hal_can_device PROPERTIES POSITION_INDEPENDENT_CODE ON)
