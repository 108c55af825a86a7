# Model tests (issue 2): loader errors, KDL oracle, derivatives, Panda test vectors, allocations,
# two-arm placement and the bimanual_model host tool.
find_package(orocos_kdl REQUIRED)

# KDL is a test-only oracle; urdfdom is used directly by the oracle to build the KDL chain.
add_library(bimanual_kdl_oracle INTERFACE)
target_include_directories(bimanual_kdl_oracle SYSTEM INTERFACE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(bimanual_kdl_oracle INTERFACE ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model)

bimanual_add_test(test_model_loader SOURCES urdf_loader_test.cpp
  LIBS bimanual_urdf LABELS model)
bimanual_add_test(test_model_kdl SOURCES model_kdl_test.cpp
  LIBS bimanual_urdf bimanual_kdl_oracle LABELS model)
bimanual_add_test(test_model_vectors SOURCES model_vectors_test.cpp
  LIBS bimanual_urdf LABELS model)
foreach(optional derivatives alloc bimanual_system)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/model_${optional}_test.cpp)
    bimanual_add_test(test_model_${optional} SOURCES model_${optional}_test.cpp
      LIBS bimanual_urdf LABELS model)
  endif()
endforeach()
if(TARGET bimanual_model AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/model_tool_test.cpp)
  bimanual_add_test(test_model_tool SOURCES model_tool_test.cpp LIBS bimanual_urdf LABELS model)
  target_compile_definitions(test_model_tool PRIVATE
    BIMANUAL_MODEL_TOOL="$<TARGET_FILE:bimanual_model>")
  add_dependencies(test_model_tool bimanual_model)
endif()
