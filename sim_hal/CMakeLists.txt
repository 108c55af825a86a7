# bimanual_sim_hal: the ODE simulation (world, arms from the URDF, pads, box, table, simulated
# Sigma.7 devices, operator scripts) and the HAL backends on it (SimArm, SimHaptic).
file(GLOB BIMANUAL_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(bimanual_sim_hal STATIC ${BIMANUAL_SIM_SOURCES})
add_library(bimanual::sim_hal ALIAS bimanual_sim_hal)
target_include_directories(bimanual_sim_hal PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(bimanual_sim_hal
  PUBLIC bimanual_hal bimanual_control
  PRIVATE bimanual_urdf PkgConfig::ODE yaml-cpp bimanual_warnings)
