# The candump log decoder tool on a hand-made log (all kinds, rejections, malformed lines).
add_test(NAME can_decode_tool
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/decode_tool_test.sh $<TARGET_FILE:bimanual_can_decode>)
set_tests_properties(can_decode_tool PROPERTIES LABELS "unit;can" TIMEOUT 60)
add_dependencies(bimanual_unit_tests bimanual_can_decode)
