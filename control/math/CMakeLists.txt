# bimanual_control_math: poses, spatial vectors, SO(3) exp/log, wrench transforms (header-only, Eigen).
bimanual_module(bimanual_control_math PUBLIC Eigen3::Eigen)
