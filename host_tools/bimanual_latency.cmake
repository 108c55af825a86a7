# bimanual_latency: wake-up latency of the firmware's PeriodicClock under the firmware's RT setup,
# printed like cyclictest's summary (tests/latency/compare_cyclictest.sh runs both).
# rt_setup.cpp is compiled in from firmware/src (the same source as bimanual_firmware_core, not a
# copy) so that the tool links libc only: no control library, no DDS.
add_executable(bimanual_latency
  ${CMAKE_CURRENT_LIST_DIR}/bimanual_latency.cpp
  ${PROJECT_SOURCE_DIR}/firmware/src/rt_setup.cpp)
target_include_directories(bimanual_latency PRIVATE ${PROJECT_SOURCE_DIR}/firmware/include)
target_link_libraries(bimanual_latency PRIVATE Threads::Threads bimanual_warnings)
install(TARGETS bimanual_latency RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
