bimanual_add_test(test_math_lie SOURCES lie_test.cpp LIBS bimanual_control_math LABELS math)
