# HAL: compile-and-contract tests of the header-only interfaces; the CAN FD parts below.
bimanual_add_test(test_hal_interfaces SOURCES hal_interfaces_test.cpp LIBS bimanual_hal LABELS hal)
add_subdirectory(can)
