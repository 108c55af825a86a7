# Google Benchmark executables (bench_*). Each benchmark has a fragment bench_<name>.cmake here;
# none of them is a ctest test: speed goals are measured and reported, never asserted.
file(GLOB BIMANUAL_BENCH_FRAGMENTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cmake)
foreach(fragment ${BIMANUAL_BENCH_FRAGMENTS})
  include(${fragment})
endforeach()
