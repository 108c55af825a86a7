# bimanual_control_operator: the remote operator's mapping (pose/twist, independent/bimanual) and feedback.
bimanual_module(bimanual_control_operator SOURCES src/operator_interface.cpp PUBLIC bimanual_control_math)
