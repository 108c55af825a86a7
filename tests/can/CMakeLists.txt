# CAN FD protocol, transports and drivers over the in-process loopback (label can).
bimanual_add_test(test_can_codec SOURCES codec_test.cpp LIBS bimanual_hal_can LABELS can)
bimanual_add_test(test_can_driver SOURCES driver_test.cpp LIBS bimanual_hal_can_device LABELS can)

# A short libFuzzer run over every frame decoder (5 x 6 s), built with clang by the script.
find_program(BIMANUAL_CLANGXX clang++)
if(BIMANUAL_CLANGXX)
  add_test(NAME fuzz_can_decoders
    COMMAND ${PROJECT_SOURCE_DIR}/tests/fuzz/run_fuzz.sh --build-dir ${CMAKE_BINARY_DIR}/fuzz
      --seconds 6)
  set_tests_properties(fuzz_can_decoders PROPERTIES LABELS "fuzz" TIMEOUT 600
    ENVIRONMENT "CLANGXX=${BIMANUAL_CLANGXX}")
endif()

# The candump log decoder tool on a hand-made log (all kinds, rejections, malformed lines).
add_test(NAME can_decode_tool
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/decode_tool_test.sh $<TARGET_FILE:bimanual_can_decode>)
set_tests_properties(can_decode_tool PROPERTIES LABELS "unit;can" TIMEOUT 60)
