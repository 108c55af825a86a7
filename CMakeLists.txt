cmake_minimum_required(VERSION 3.25)
project(bimanual
  VERSION 0.1.0
  DESCRIPTION "Collaborative bimanual manipulation controller: Task-Space SEIKO + Fractal Impedance Control"
  LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# BIMANUAL_CORE_ONLY builds just what a cross toolchain can build without target libraries:
# hal (with hal/can), control without control/urdf, and firmware's rt, alloc_probe and loop (the
# loop core). It looks for no urdfdom, yaml-cpp, ODE or Cyclone DDS.
option(BIMANUAL_CORE_ONLY "Build only hal, control and the loop core (Eigen only)" OFF)
option(BIMANUAL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(BIMANUAL_BUILD_BENCHMARKS "Build the Google Benchmark executables" ON)
option(BIMANUAL_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
# The libFuzzer targets of tests/fuzz (clang; the fuzz preset sets the sanitizer flags).
option(BIMANUAL_BUILD_FUZZERS "Build the libFuzzer targets and their short runs as tests" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(cmake/BimanualWarnings.cmake)
include(cmake/BimanualModule.cmake)
include(cmake/BimanualLayering.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

if(NOT BIMANUAL_CORE_ONLY)
  find_package(urdfdom REQUIRED)
  find_package(yaml-cpp REQUIRED)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
  pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)
  find_package(CycloneDDS 0.10 REQUIRED)
  find_package(OpenSSL 3 REQUIRED)  # DDS Security's file checks (firmware/telemetry)
endif()

# Dependencies point one way (README, "Layout"; docs/architecture.md): hal <- control <- the loop
# core (firmware/loop); sim_hal and hal/can implement hal, and firmware/run picks one of them;
# host_tools and tests may use everything.
add_subdirectory(hal)
add_subdirectory(control)
add_subdirectory(firmware)

if(NOT BIMANUAL_CORE_ONLY)
  add_subdirectory(sim_hal)
  add_subdirectory(host_tools)

  if(BIMANUAL_BUILD_TESTS)
    enable_testing()
    find_package(GTest REQUIRED)
    add_subdirectory(tests)
  endif()
  if(BIMANUAL_BUILD_FUZZERS)
    enable_testing()
    add_subdirectory(tests/fuzz)
  endif()
endif()
# The loop core stands on hal and control alone (README, "Layout").
bimanual_forbid_dependencies(bimanual_firmware_loop FORBIDDEN CycloneDDS::ddsc yaml-cpp
  PkgConfig::ODE PkgConfig::TINYXML urdfdom::urdfdom_model nlohmann_json::nlohmann_json
  bimanual_control_urdf bimanual_firmware_telemetry bimanual_firmware_config bimanual_sim_world OpenSSL::Crypto)
bimanual_poison_includes(
  TARGETS bimanual_hal bimanual_control_math bimanual_control_model bimanual_control_qp
    bimanual_control_seiko bimanual_control_fic bimanual_control_admittance
    bimanual_control_operator bimanual_control_pipeline bimanual_firmware_rt bimanual_firmware_loop
  HEADERS dds/dds.h yaml-cpp/yaml.h ode/ode.h urdf_parser/urdf_parser.h urdf_model/model.h
    tinyxml.h nlohmann/json.hpp fstream)
bimanual_write_module_list()
include(cmake/BimanualInstall.cmake)
