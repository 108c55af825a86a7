# bimanual_firmware_config: init-time configuration: the one YAML reader (file:line:col errors, unknown keys
# rejected) and the loaders of the system configuration and of scenarios.
bimanual_module(bimanual_firmware_config SOURCES src/yaml_reader.cpp src/system_config.cpp src/scenario.cpp
  PUBLIC bimanual_firmware_loop bimanual_control_pipeline yaml-cpp Eigen3::Eigen)
