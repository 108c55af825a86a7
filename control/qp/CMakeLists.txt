# bimanual_control_qp: the fixed-size dense QP solver (compile-time sizes, capped, with a status).
bimanual_module(bimanual_control_qp SOURCES src/qp_problem.cpp PUBLIC Eigen3::Eigen)
