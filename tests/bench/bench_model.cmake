# bench_model: our fixed-size model vs orocos KDL (test-only oracle) on the same configurations.
# Pairs are named BM_<Algorithm>/ours and BM_<Algorithm>/kdl. Not a ctest test.
find_package(orocos_kdl REQUIRED)
add_executable(bench_model ${CMAKE_CURRENT_LIST_DIR}/bench_model.cpp)
target_include_directories(bench_model SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_include_directories(bench_model PRIVATE ${PROJECT_SOURCE_DIR}/tests/model
  ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(bench_model PRIVATE BIMANUAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BIMANUAL_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
target_link_libraries(bench_model PRIVATE bimanual_urdf bimanual_control benchmark::benchmark
  ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model bimanual_warnings)
