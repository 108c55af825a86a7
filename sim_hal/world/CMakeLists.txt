# bimanual_sim_world: the ODE world (arms from the URDF, pads, object, table, fixtures), the
# simulated Sigma.7 mechanisms and the scripted operators. Its configuration is plain structs
# (config.hpp; the arms' chain is a urdf::ChainSpec's); config/sim.yaml is read by firmware/config,
# so sim_hal links no yaml-cpp.
bimanual_module(bimanual_sim_world
  SOURCES src/world.cpp src/kinematics.cpp src/config.cpp src/haptic_device.cpp src/script.cpp
  PUBLIC bimanual_hal bimanual_control_model bimanual_control_urdf
  PRIVATE PkgConfig::ODE)
