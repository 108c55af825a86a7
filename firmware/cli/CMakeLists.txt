# bimanual_firmware_cli: the command-line values of every executable, checked the same way.
bimanual_module(bimanual_firmware_cli SOURCES src/values.cpp)
