# Cross toolchain for an aarch64 control computer, with Debian's g++-aarch64-linux-gnu.
# Only the target-independent part is built (BIMANUAL_CORE_ONLY): Eigen is header-only and found
# from the build machine's /usr/include/eigen3; urdfdom, ODE and Cyclone DDS would need the
# target's libraries (a sysroot), which this toolchain does not provide.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
# Eigen's CMake package lives in the build machine's /usr/share; it is header-only.
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
list(APPEND CMAKE_PREFIX_PATH /usr/share/eigen3/cmake)
