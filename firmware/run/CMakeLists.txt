# bimanual_firmware_run: a run of the loop on a backend: the simulated (ODE) and the CAN devices behind
# the HAL, built from a scenario.
bimanual_module(bimanual_firmware_run SOURCES src/sim_backend.cpp src/can_backend.cpp
  PUBLIC bimanual_firmware_loop bimanual_firmware_config bimanual_sim_devices bimanual_sim_world bimanual_hal_can_host
  PRIVATE bimanual_control_urdf)
