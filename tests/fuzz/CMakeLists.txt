# A short libFuzzer run over every frame decoder (5 x 6 s), built with clang by the script.
find_program(BIMANUAL_CLANGXX clang++)
if(NOT BIMANUAL_CLANGXX)
  message(FATAL_ERROR "tests/fuzz needs clang++ (toolchain/packages.txt installs clang)")
endif()
add_test(NAME fuzz_can_decoders
  COMMAND ${PROJECT_SOURCE_DIR}/tests/fuzz/run_fuzz.sh --build-dir ${CMAKE_BINARY_DIR}/fuzz
    --seconds 6)
set_tests_properties(fuzz_can_decoders PROPERTIES LABELS "fuzz" TIMEOUT 600
  ENVIRONMENT "CLANGXX=${BIMANUAL_CLANGXX}")
