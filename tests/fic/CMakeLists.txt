# Interaction controller, admittance, state estimator and operator interface (issue 5).
bimanual_add_test(test_fic_lie SOURCES lie_test.cpp LIBS bimanual_control LABELS fic)
bimanual_add_test(test_fic_laws SOURCES laws_test.cpp LIBS bimanual_control LABELS fic)
bimanual_add_test(test_fic_passivity SOURCES passivity_test.cpp LIBS bimanual_control LABELS fic)
bimanual_add_test(test_fic_interaction SOURCES interaction_test.cpp
  LIBS bimanual_control bimanual_urdf LABELS fic)
bimanual_add_test(test_fic_admittance_operator SOURCES admittance_operator_test.cpp
  LIBS bimanual_control LABELS fic)
