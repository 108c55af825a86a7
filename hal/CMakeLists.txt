# bimanual_hal: the hardware abstraction layer (value types and device interfaces, std + Eigen only).
add_library(bimanual_hal INTERFACE)
add_library(bimanual::hal ALIAS bimanual_hal)
target_include_directories(bimanual_hal INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(bimanual_hal INTERFACE Eigen3::Eigen)
add_subdirectory(can)
