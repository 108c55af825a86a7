# bimanual_firmware_cli: the command line of every executable (its flags, then their values),
# checked the same way.
bimanual_module(bimanual_firmware_cli SOURCES src/values.cpp src/args.cpp)
