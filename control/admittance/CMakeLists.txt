# bimanual_control_admittance: the object admittance (eqs. 9-10) and the external-wrench estimator.
bimanual_module(bimanual_control_admittance SOURCES src/admittance.cpp PUBLIC bimanual_control_model bimanual_control_math)
