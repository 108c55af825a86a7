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

# bimanual_unit_tests: every test labelled "unit" and, through their own add_dependencies, the
# programs they start. The sanitizer stage of toolchain/test.sh builds only this target: it runs
# only that label, and the scenario, HIL and benchmark executables take a third of its build.
add_custom_target(bimanual_unit_tests)

# bimanual_add_test(NAME SOURCES... [LIBS ...] [LABELS ...] [TIMEOUT s] [RUNNER cmd] [NOT_UNIT]):
# one gtest executable registered with ctest under its own name (gtest_discover_tests would hide a
# crash in one case; one ctest entry per executable keeps the output readable and the suite fast
# to enumerate). Labelled "unit" unless NOT_UNIT (tests of simulated minutes, which the sanitizer
# preset leaves to dev); RUNNER runs it through a wrapper (e.g. ${BIMANUAL_NETNS_RUN}); TIMEOUT
# defaults to 600 s.
function(bimanual_add_test name)
  cmake_parse_arguments(T "NOT_UNIT" "TIMEOUT;RUNNER" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE bimanual_test_support ${T_LIBS})
  add_test(NAME ${name} COMMAND ${T_RUNNER} $<TARGET_FILE:${name}>)
  set(labels ${T_LABELS})
  if(NOT T_NOT_UNIT)
    list(PREPEND labels unit)
    add_dependencies(bimanual_unit_tests ${name})
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${labels}" TIMEOUT ${T_TIMEOUT})
endfunction()
