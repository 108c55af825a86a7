# bimanual_firmware_remote: the remote haptic device (a Sigma.7-like HAL device whose states arrive
# from another thread, the DDS link), its link-age watch and the clutch re-engage rule. No DDS.
bimanual_module(bimanual_firmware_remote
  SOURCES src/remote_haptic.cpp
  PUBLIC bimanual_hal bimanual_firmware_loop
  PRIVATE bimanual_control_math)
