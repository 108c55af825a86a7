bimanual_add_test(test_qp_file SOURCES qp_file_test.cpp LIBS bimanual_host_qp_file LABELS qp)
