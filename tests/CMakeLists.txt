# The GoogleTest suite. Each area has its own folder; bench/ holds the Google Benchmark executables
# (never timed tests). support/ has the shared test main and helpers.
add_subdirectory(support)
foreach(area model qp seiko fic hal sim firmware loop scenarios can hil fuzz deploy latency)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
if(BIMANUAL_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
