# bimanual_hal_can_codec: CAN FD frames of the protocol, encoded and checked (no I/O).
bimanual_module(bimanual_hal_can_codec SOURCES src/protocol.cpp PUBLIC bimanual_hal)
