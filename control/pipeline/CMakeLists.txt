# bimanual_control_pipeline: one controller cycle between the HAL read and the HAL write (Fig. 2):
# estimation -> operator mapping -> admittance -> SEIKO -> interaction controller.
bimanual_module(bimanual_control_pipeline SOURCES src/controller.cpp src/mode.cpp
  PUBLIC bimanual_control_seiko bimanual_control_fic bimanual_control_admittance bimanual_control_operator bimanual_control_model bimanual_hal)
