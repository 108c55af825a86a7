# bimanual_latency: wake-up latency of the firmware's PeriodicClock under the firmware's RT setup,
# printed like cyclictest's summary (tests/latency/compare_cyclictest.sh runs both).
add_executable(bimanual_latency bimanual_latency.cpp)
target_link_libraries(bimanual_latency PRIVATE bimanual_firmware_rt bimanual_firmware_cli bimanual_warnings)
install(TARGETS bimanual_latency RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
