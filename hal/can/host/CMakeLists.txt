# bimanual_hal_can_host: the HAL's arm and haptic interfaces implemented over CAN FD (the host side).
bimanual_module(bimanual_hal_can_host SOURCES src/host_link.cpp src/can_arm.cpp src/can_haptic.cpp
  PUBLIC bimanual_hal_can_transport bimanual_hal_can_codec bimanual_hal)
