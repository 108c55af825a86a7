# Model tests: KDL oracle, derivatives, Panda test vectors, allocations, two-arm placement.
find_package(orocos_kdl REQUIRED)
# KDL is a test-only oracle; urdfdom is used directly by the oracle to build the KDL chain.
add_library(bimanual_kdl_oracle INTERFACE)
target_include_directories(bimanual_kdl_oracle SYSTEM INTERFACE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(bimanual_kdl_oracle INTERFACE ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model)
bimanual_add_test(test_model_kdl SOURCES model_kdl_test.cpp
  LIBS bimanual_control_urdf bimanual_kdl_oracle LABELS model)
foreach(t vectors derivatives alloc bimanual_system)
  bimanual_add_test(test_model_${t} SOURCES model_${t}_test.cpp LIBS bimanual_control_urdf LABELS model)
endforeach()
