# bimanual_test_support: the one support library of the tests: paths to the shipped robot
# description and data, the Panda loader, each test's own temporary directory (temp_dir.hpp),
# shared fixtures and oracles, and the allocation probe. Header-only: a header that needs a module
# (panda.hpp: bimanual_control_urdf) says so, and the test links that module.
add_library(bimanual_test_support INTERFACE)
target_include_directories(bimanual_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(bimanual_test_support INTERFACE
  BIMANUAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BIMANUAL_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../data")
set(BIMANUAL_NETNS_RUN ${CMAKE_CURRENT_SOURCE_DIR}/netns_run.sh CACHE INTERNAL "")
target_link_libraries(bimanual_test_support INTERFACE GTest::gtest GTest::gtest_main
  bimanual_firmware_alloc_probe bimanual_warnings)

# bimanual_add_test(NAME SOURCES... [LIBS ...] [LABELS ...]): one gtest executable registered with
# ctest (gtest_discover_tests would hide a crash in one case; one ctest entry per executable keeps
# the output readable and the suite fast to enumerate).
function(bimanual_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE bimanual_test_support ${T_LIBS})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS "unit;${T_LABELS}" TIMEOUT 600)
endfunction()
