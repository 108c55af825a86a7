# host_tools: command-line programs for users and CI, one folder each; they may use everything.
foreach(tool qp_file campaign can_decode can_emulator console latency model plot record station
             teleop)
  add_subdirectory(${tool})
endforeach()
# Every tool in build/<preset>/host_tools/, where the README's commands find them.
foreach(tool bimanual_can_decode bimanual_can_emulator bimanual_console bimanual_latency bimanual_model
             bimanual_record bimanual_station
             bimanual_teleop)
  set_target_properties(${tool} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/host_tools)
endforeach()
