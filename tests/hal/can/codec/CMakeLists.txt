# CAN FD frame codecs (label can).
bimanual_add_test(test_can_codec SOURCES codec_test.cpp LIBS bimanual_hal_can_codec LABELS can)
