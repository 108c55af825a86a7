# bench_sim: headless stepping of the ODE world (two arms + box + pads + table) at 1 kHz, with
# and without a grasp. Real-time factor = steps/s * dt. Not a ctest test.
add_executable(bench_sim ${CMAKE_CURRENT_LIST_DIR}/bench_sim.cpp)
target_include_directories(bench_sim PRIVATE ${PROJECT_SOURCE_DIR}/tests/sim
  ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(bench_sim PRIVATE BIMANUAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BIMANUAL_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
target_link_libraries(bench_sim PRIVATE bimanual_sim_hal bimanual_control bimanual_urdf
  bimanual_alloc_probe benchmark::benchmark GTest::gtest bimanual_warnings)
