# QP solver tests: hand-checked problems, KKT checks, failure statuses, warm start, allocations,
# the QP file format and the cvxopt oracle (run with Debian's /usr/bin/python3).
bimanual_add_test(test_qp_solver SOURCES qp_solver_test.cpp LIBS bimanual_control LABELS qp)
bimanual_add_test(test_qp_file SOURCES qp_file_test.cpp LIBS bimanual_control LABELS qp)
bimanual_add_test(test_qp_cvxopt SOURCES qp_cvxopt_test.cpp LIBS bimanual_control LABELS qp)
