# CAN FD protocol, transports and drivers over the in-process loopback (label can).
bimanual_add_test(test_can_codec SOURCES codec_test.cpp LIBS bimanual_hal_can LABELS can)
bimanual_add_test(test_can_driver SOURCES driver_test.cpp LIBS bimanual_hal_can_device LABELS can)
