# CanArm / CanHaptic against the device side over the in-process loopback bus (label can).
bimanual_add_test(test_can_driver SOURCES driver_test.cpp
  LIBS bimanual_hal_can_host bimanual_hal_can_device LABELS can)
