# Google Benchmark and timing executables (bench_*): speed goals are measured and reported, never
# asserted; none of them is a ctest test.
find_package(orocos_kdl REQUIRED)
# bench_model: our fixed-size model vs orocos KDL (test-only oracle) on the same configurations.
add_executable(bench_model bench_model.cpp)
target_include_directories(bench_model SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(bench_model PRIVATE bimanual_test_support bimanual_control_urdf benchmark::benchmark
  ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model)
# bench_qp: replays a QP file through the fixed-size solver (cold and warm), a measuring tool.
add_executable(bench_qp bench_qp.cpp)
target_link_libraries(bench_qp PRIVATE bimanual_test_support bimanual_host_qp_file)
# The tool is tested (not timed): its --generate and --solutions outputs are checked against the
# in-process generator and solver.
bimanual_add_test(test_bench_qp_tool SOURCES bench_qp_tool_test.cpp LIBS bimanual_host_qp_file LABELS qp)
target_compile_definitions(test_bench_qp_tool PRIVATE BENCH_QP_EXE="$<TARGET_FILE:bench_qp>")
add_dependencies(test_bench_qp_tool bench_qp)
# bench_seiko: one SEIKO iteration (build + solve), warm and cold; SQP iterations to converge.
add_executable(bench_seiko bench_seiko.cpp)
target_link_libraries(bench_seiko PRIVATE bimanual_test_support bimanual_control_urdf bimanual_control_seiko
  bimanual_firmware_run benchmark::benchmark)
# bench_sim: headless stepping of the ODE world at 1 kHz, with and without a grasp.
add_executable(bench_sim bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE bimanual_test_support bimanual_sim_devices bimanual_control_urdf
  benchmark::benchmark)
