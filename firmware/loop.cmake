# bimanual_firmware_core: the loop's building blocks (RT setup, clock, state machine, safety).
add_library(bimanual_firmware_core STATIC
  ${CMAKE_CURRENT_LIST_DIR}/src/rt_setup.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/state_machine.cpp)
target_include_directories(bimanual_firmware_core PUBLIC ${CMAKE_CURRENT_LIST_DIR}/include)
target_link_libraries(bimanual_firmware_core PUBLIC bimanual_control bimanual_hal bimanual_telemetry Threads::Threads
  PRIVATE bimanual_warnings)

# bimanual_config: init-time YAML configuration reading (yaml-cpp), with located error messages.
add_library(bimanual_config STATIC ${CMAKE_CURRENT_LIST_DIR}/src/yaml_reader.cpp)
target_include_directories(bimanual_config PUBLIC ${CMAKE_CURRENT_LIST_DIR}/include)
target_link_libraries(bimanual_config PUBLIC yaml-cpp Eigen3::Eigen PRIVATE bimanual_warnings)

# bimanual_summary: the end-of-run summary (JSON via nlohmann-json, init/shutdown only).
find_package(nlohmann_json 3 REQUIRED)
add_library(bimanual_summary STATIC ${CMAKE_CURRENT_LIST_DIR}/src/run_summary.cpp)
target_include_directories(bimanual_summary PUBLIC ${CMAKE_CURRENT_LIST_DIR}/include)
target_link_libraries(bimanual_summary PUBLIC nlohmann_json::nlohmann_json PRIVATE bimanual_warnings)
