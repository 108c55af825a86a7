bimanual_add_test(test_rt SOURCES rt_test.cpp LIBS bimanual_firmware_rt)
