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

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(cmake/BimanualWarnings.cmake)
include(cmake/BimanualModule.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

# Where the robot description and configuration live in the source tree; binaries get this as the
# default search root so that they run from the build tree without installing.
set(BIMANUAL_SHARE_DIR "${CMAKE_CURRENT_SOURCE_DIR}" CACHE PATH "Root of robots/ and config/")

if(NOT BIMANUAL_CORE_ONLY)
  find_package(urdfdom REQUIRED)
  find_package(yaml-cpp REQUIRED)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
  find_package(CycloneDDS 0.10 REQUIRED)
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
endif()
include(cmake/BimanualInstall.cmake)
