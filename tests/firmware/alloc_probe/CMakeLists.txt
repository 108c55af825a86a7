bimanual_add_test(test_alloc_probe SOURCES alloc_probe_test.cpp LIBS Eigen3::Eigen Threads::Threads)
