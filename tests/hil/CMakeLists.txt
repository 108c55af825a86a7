# HIL tests over a real vcan0 (label hil; names contain "hil"). They run inside a user-mode Linux
# guest through run_in_uml.sh (or directly where the kernel has vcan). `ctest -L hil` runs exactly
# them; they are not part of the `unit` label.
# AddressSanitizer cannot map its shadow memory inside the UML guest (tried: the process dies at
# start-up), so a sanitized build does not define the HIL suite; it runs in the plain presets, and
# the same driver code runs under ASan in tests/hal/can over the loopback transport.
if(CMAKE_CXX_FLAGS MATCHES "sanitize=(address|memory|thread)")
  message(STATUS "tests/hil: not defined in a sanitizer build (ASan does not run in the UML guest)")
  return()
endif()

set(BIMANUAL_UML_RUNNER ${CMAKE_CURRENT_SOURCE_DIR}/run_in_uml.sh)

add_executable(test_hil_can hil_can_test.cpp)
target_link_libraries(test_hil_can PRIVATE bimanual_test_support bimanual_hal_can_device
  bimanual_hal_can_host)
target_compile_definitions(test_hil_can PRIVATE
  BIMANUAL_CAN_EMULATOR="$<TARGET_FILE:bimanual_can_emulator>")
add_dependencies(test_hil_can bimanual_can_emulator)

add_test(NAME hil_can_driver_emulator
  COMMAND ${BIMANUAL_UML_RUNNER} --timeout 900 -- $<TARGET_FILE:test_hil_can>)
add_test(NAME hil_can_utils_interop
  COMMAND ${BIMANUAL_UML_RUNNER} --timeout 600 --
    ${CMAKE_CURRENT_SOURCE_DIR}/hil_can_utils.sh $<TARGET_FILE:bimanual_can_decode>
    $<TARGET_FILE:bimanual_can_emulator> $<TARGET_FILE:test_hil_can>)
set_tests_properties(hil_can_driver_emulator hil_can_utils_interop PROPERTIES
  LABELS "hil" TIMEOUT 1000 RUN_SERIAL TRUE)

# The box-translation scenario over CAN FD (bimanual_fw --backend can <-> vcan0..3 <-> emulator's
# ODE plant), 60 s of 1 kHz cycles, compared with the sim backend. ~4 min on the loaded 2-core
# machine (the guest runs a cycle in ~3.7 ms, see docs/can_protocol.md §9); up to 3 attempts.
add_test(NAME hil_can_box_translation
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hil_box_translation.sh $<TARGET_FILE:bimanual_fw>
    $<TARGET_FILE:bimanual_can_emulator> ${PROJECT_SOURCE_DIR}/config/scenarios/box_translation.yaml
    ${BIMANUAL_UML_RUNNER})
set_tests_properties(hil_can_box_translation PROPERTIES LABELS "hil" TIMEOUT 3000 RUN_SERIAL TRUE)
