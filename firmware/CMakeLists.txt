# firmware: the program that runs on the control computer, one folder per job. The loop core
# (loop, and control's pipeline beneath it) links no DDS, yaml-cpp, ODE or file I/O: telemetry
# leaves it through TelemetryRings, which firmware/telemetry drains (tests/firmware/loop checks).
add_subdirectory(rt)           # real-time setup and the periodic clock: bimanual_firmware_rt
add_subdirectory(cli)          # command-line values, checked: bimanual_firmware_cli
add_subdirectory(alloc_probe)  # counts heap allocations (link into executables): bimanual_firmware_alloc_probe
add_subdirectory(loop)         # the loop core: bimanual_firmware_loop
if(NOT BIMANUAL_CORE_ONLY)
  add_subdirectory(remote)     # the remote haptic device (no DDS): bimanual_firmware_remote
  add_subdirectory(telemetry)  # Cyclone DDS telemetry and commands: bimanual_firmware_telemetry
  add_subdirectory(config)     # the one YAML reader, system and scenario loading: bimanual_firmware_config
  add_subdirectory(report)     # the run's summary and CSV: bimanual_firmware_report
  add_subdirectory(run)        # the backends and the schedule of a run: bimanual_firmware_run
  add_subdirectory(app)        # bimanual_fw, the main program
endif()
