bimanual_add_test(test_operator SOURCES operator_test.cpp LIBS bimanual_control_operator
  LABELS operator)
