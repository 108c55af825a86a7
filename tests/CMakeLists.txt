# The test suite mirrors the code: tests/<folder>/ tests <folder>/ of the source tree, with one
# shared support library (support/). End-to-end suites that cross every folder: scenarios/ (the
# shipped scenarios through bimanual_fw), hil/ (CAN over vcan in a user-mode Linux guest), fuzz/,
# deploy/, latency/; bench/ holds the Google Benchmark executables (never timed tests).
add_subdirectory(support)
foreach(area hal control firmware sim_hal host_tools docs scenarios hil fuzz deploy latency)
  add_subdirectory(${area})
endforeach()
if(BIMANUAL_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
