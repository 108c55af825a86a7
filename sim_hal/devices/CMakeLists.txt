# bimanual_sim_devices: the HAL's arm and haptic interfaces implemented on the simulated world.
bimanual_module(bimanual_sim_devices SOURCES src/sim_arm.cpp src/sim_haptic.cpp
  PUBLIC bimanual_sim_world bimanual_hal bimanual_control_model)
