# The test suite mirrors the code: tests/<folder>/ tests <folder>/ of the source tree, with one
# shared support library (support/). End-to-end suites that cross every folder: scenarios/ (the
# shipped scenarios through bimanual_fw), hil/ (CAN over vcan in a user-mode Linux guest), deploy/,
# latency/; bench/ holds the Google Benchmark executables (never timed tests). fuzz/ holds the
# libFuzzer targets, built and run by their own preset (fuzz: clang), not by this suite.
add_subdirectory(support)
foreach(area hal control firmware sim_hal host_tools docs scenarios hil deploy latency)
  add_subdirectory(${area})
endforeach()
if(BIMANUAL_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
