# bimanual_hal_can_device: the device side of the protocol (plants, reactive devices) and the
# fault-injecting gremlin, for the emulator and the tests.
bimanual_module(bimanual_hal_can_device SOURCES src/device.cpp src/gremlin.cpp
  PUBLIC bimanual_hal_can_transport bimanual_hal_can_codec)
