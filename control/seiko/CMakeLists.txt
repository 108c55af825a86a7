# bimanual_control_seiko: Task-Space SEIKO, one SQP iteration per cycle over both arms and both wrenches.
bimanual_module(bimanual_control_seiko SOURCES src/grasp_check.cpp src/seiko.cpp src/seiko_config.cpp
  PUBLIC bimanual_control_model bimanual_control_qp bimanual_control_math bimanual_hal)
