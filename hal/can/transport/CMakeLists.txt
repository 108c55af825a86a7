# bimanual_hal_can_transport: moving frames: SocketCAN (one socket per bus, or one hub for all) and an
# in-process loopback bus for tests.
bimanual_module(bimanual_hal_can_transport
  SOURCES src/transport.cpp src/loopback_transport.cpp src/socketcan_transport.cpp src/socketcan_hub.cpp
  PUBLIC bimanual_hal_can_codec bimanual_hal)
