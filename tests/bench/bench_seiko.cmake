# bench_seiko: one SEIKO iteration (build + solve), warm and cold, p50/p99/max and the build/solve
# split; SQP iterations to converge to a fixed target. Not a ctest test.
add_executable(bench_seiko ${CMAKE_CURRENT_LIST_DIR}/bench_seiko.cpp)
target_include_directories(bench_seiko PRIVATE ${PROJECT_SOURCE_DIR}/tests/seiko
  ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(bench_seiko PRIVATE BIMANUAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BIMANUAL_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
target_link_libraries(bench_seiko PRIVATE bimanual_urdf bimanual_control benchmark::benchmark
  bimanual_warnings)
