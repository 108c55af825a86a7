# bimanual_firmware_config: init-time configuration: the one YAML reader (file:line:col errors, unknown keys
# rejected) and the loaders of the system configuration, of the simulation's sim.yaml and of
# scenarios. It links bimanual_sim_world for the plain structs of the simulation's configuration
# (sim::SimConfig, sim_hal/world/include/bimanual/sim_hal/world/config.hpp) that it fills: sim_hal
# reads no YAML itself.
bimanual_module(bimanual_firmware_config
  SOURCES src/yaml_reader.cpp src/system_config.cpp src/sim_config.cpp src/scenario.cpp
  PUBLIC bimanual_firmware_loop bimanual_firmware_remote bimanual_control_pipeline bimanual_control_urdf
  bimanual_sim_world yaml-cpp Eigen3::Eigen)
