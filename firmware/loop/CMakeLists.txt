# bimanual_firmware_loop: the loop core: the 1 kHz cycle (read, commands, controller pipeline, safety,
# write, telemetry rings), the latched state machine and the command vocabulary.
bimanual_module(bimanual_firmware_loop
  SOURCES src/control_loop.cpp src/state_machine.cpp src/commands_validation.cpp src/telemetry_types.cpp
  PUBLIC bimanual_control_pipeline bimanual_hal bimanual_firmware_rt)
