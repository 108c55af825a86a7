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

# bimanual_loop: the controller pipeline and the real-time loop (no DDS calls: it only pushes into
# the telemetry rings), plus configuration and scenario loading.
add_library(bimanual_loop STATIC
  ${CMAKE_CURRENT_LIST_DIR}/src/controller.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/control_loop.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/csv_log.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/system_config.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/scenario.cpp)
target_include_directories(bimanual_loop PUBLIC ${CMAKE_CURRENT_LIST_DIR}/include)
target_link_libraries(bimanual_loop PUBLIC bimanual_firmware_core bimanual_config bimanual_telemetry
  bimanual_control bimanual_hal PRIVATE bimanual_warnings)

# bimanual_sim_backend: the ODE world behind the HAL interfaces, as bimanual_fw --backend sim
# builds it from a scenario (also used by the closed-loop tests and the CAN emulator's ODE plant).
# The loop library itself knows no backend.
add_library(bimanual_sim_backend STATIC ${CMAKE_CURRENT_LIST_DIR}/src/sim_backend.cpp)
target_include_directories(bimanual_sim_backend PUBLIC ${CMAKE_CURRENT_LIST_DIR}/include)
target_link_libraries(bimanual_sim_backend PUBLIC bimanual_loop bimanual_sim_hal
  PRIVATE bimanual_urdf bimanual_warnings)

# bimanual_fw: the main program, with the sim backend and the CAN backend (hal/can drivers).
add_executable(bimanual_fw
  ${CMAKE_CURRENT_LIST_DIR}/src/bimanual_fw.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/can_backend.cpp)
target_link_libraries(bimanual_fw PRIVATE bimanual_loop bimanual_sim_backend bimanual_summary
  bimanual_sim_hal bimanual_urdf bimanual_hal_can bimanual_alloc_probe bimanual_warnings)
target_compile_definitions(bimanual_fw PRIVATE BIMANUAL_SHARE_DIR="${BIMANUAL_SHARE_DIR}")
install(TARGETS bimanual_fw RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
