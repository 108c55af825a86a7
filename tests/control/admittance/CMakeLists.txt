bimanual_add_test(test_admittance SOURCES admittance_test.cpp LIBS bimanual_control_admittance
  LABELS admittance)
