# bimanual_firmware_alloc_probe: counts heap allocations of the whole process (malloc family and operator
# new) so that tests and the firmware can prove the real-time loop allocates nothing. Link it only
# into executables: it interposes the allocator.
bimanual_module(bimanual_firmware_alloc_probe SOURCES src/alloc_probe.cpp)
