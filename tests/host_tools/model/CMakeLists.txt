bimanual_add_test(test_model_tool SOURCES model_tool_test.cpp LIBS bimanual_control_urdf LABELS model)
target_compile_definitions(test_model_tool PRIVATE BIMANUAL_MODEL_TOOL="$<TARGET_FILE:bimanual_model>")
add_dependencies(test_model_tool bimanual_model)
