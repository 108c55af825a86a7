# bimanual_urdf: init-time loader that turns a URDF (urdfdom) into a fixed-size ChainModel.
file(GLOB BIMANUAL_URDF_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(bimanual_urdf STATIC ${BIMANUAL_URDF_SOURCES})
add_library(bimanual::urdf ALIAS bimanual_urdf)
target_include_directories(bimanual_urdf PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(bimanual_urdf PUBLIC bimanual_control PRIVATE urdfdom::urdfdom_model bimanual_warnings)
