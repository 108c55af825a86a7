# hal: the device interfaces and their value types (std + Eigen only), and the CAN FD drivers.
bimanual_module(bimanual_hal PUBLIC Eigen3::Eigen)
add_subdirectory(can)
