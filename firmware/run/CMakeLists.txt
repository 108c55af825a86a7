# bimanual_firmware_run: a run of the loop on a backend, built from a scenario: the simulated (ODE)
# and the CAN devices behind the HAL, and the one schedule of a cycle (run.hpp).
bimanual_module(bimanual_firmware_run SOURCES src/sim_backend.cpp src/can_backend.cpp src/run.cpp
  src/trace.cpp
  PUBLIC bimanual_firmware_loop bimanual_firmware_config bimanual_firmware_report
  bimanual_sim_devices bimanual_sim_world bimanual_hal_can_host bimanual_firmware_rt
  bimanual_firmware_alloc_probe
  PRIVATE bimanual_control_urdf)
