# bimanual_plot on a CSV set made by bimanual_record's column layout (python3-matplotlib).
add_test(NAME test_bimanual_plot
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_test.py
          ${PROJECT_SOURCE_DIR}/host_tools/plot/bimanual_plot.py)
set_tests_properties(test_bimanual_plot PROPERTIES LABELS "unit;firmware" TIMEOUT 120)
