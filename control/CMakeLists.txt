# bimanual_control: the real-time control library (model algorithms, QP solver, SEIKO, FIC laws).
# Depends on Eigen only: no device, no DDS, no file parsing. The URDF loader is a separate target
# (control/urdf) because it is init-time code with an urdfdom dependency.
file(GLOB BIMANUAL_CONTROL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(bimanual_control STATIC ${BIMANUAL_CONTROL_SOURCES})
add_library(bimanual::control ALIAS bimanual_control)
target_include_directories(bimanual_control PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(bimanual_control PUBLIC Eigen3::Eigen PRIVATE bimanual_warnings)
# Debug builds arm Eigen's own guard: any heap allocation inside a region marked with
# Eigen::internal::set_is_malloc_allowed(false) asserts.
target_compile_definitions(bimanual_control PUBLIC $<$<CONFIG:Debug>:EIGEN_RUNTIME_NO_MALLOC>)

# bimanual_alloc_probe: counts heap allocations of the whole process (malloc family and operator
# new) so that tests and the firmware can prove the real-time loop allocates nothing. Link it only
# into executables: it interposes the allocator.
add_library(bimanual_alloc_probe STATIC rt/alloc_probe.cpp)
target_include_directories(bimanual_alloc_probe PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(bimanual_alloc_probe PRIVATE bimanual_warnings)
