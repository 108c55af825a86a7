# QP solver: hand-checked problems, KKT checks, failure statuses, warm start, allocations, and the
# cvxopt oracle (run with Debian's /usr/bin/python3).
bimanual_add_test(test_qp_solver SOURCES qp_solver_test.cpp LIBS bimanual_control_qp LABELS qp)
bimanual_add_test(test_qp_cvxopt SOURCES qp_cvxopt_test.cpp LIBS bimanual_host_qp_file LABELS qp)
