# bimanual_control_fic: the interaction controller (joint PD, Cartesian NLPD, relative-pose PD, compensation).
bimanual_module(bimanual_control_fic SOURCES src/interaction_controller.cpp src/nlpd.cpp
  PUBLIC bimanual_control_model bimanual_control_math)
