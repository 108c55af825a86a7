# bimanual_station: a scripted remote operator on two simulated Sigma.7 handles, over DDS.
find_package(nlohmann_json 3 REQUIRED)
add_executable(bimanual_station bimanual_station.cpp)
target_link_libraries(bimanual_station PRIVATE bimanual_firmware_config bimanual_firmware_telemetry
  bimanual_firmware_cli bimanual_sim_world nlohmann_json::nlohmann_json bimanual_warnings)
install(TARGETS bimanual_station RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
