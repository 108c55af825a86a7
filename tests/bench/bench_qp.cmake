# bench_qp: replays a QP file through the fixed-size solver (cold and warm), a measuring tool.
add_executable(bench_qp ${CMAKE_CURRENT_LIST_DIR}/bench_qp.cpp)
target_include_directories(bench_qp PRIVATE ${PROJECT_SOURCE_DIR}/tests/qp)
target_link_libraries(bench_qp PRIVATE bimanual_control bimanual_warnings)

# The tool is tested (not timed): its --generate and --solutions outputs are checked against the
# in-process generator and solver.
bimanual_add_test(test_bench_qp_tool SOURCES ${PROJECT_SOURCE_DIR}/tests/qp/bench_qp_tool_test.cpp
  LIBS bimanual_control LABELS qp)
target_compile_definitions(test_bench_qp_tool PRIVATE BENCH_QP_EXE="$<TARGET_FILE:bench_qp>")
add_dependencies(test_bench_qp_tool bench_qp)
