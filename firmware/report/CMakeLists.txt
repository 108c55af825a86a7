# bimanual_firmware_report: what a run reports at its end: the summary (JSON, and a few lines for a
# person) and the CSV log of the loop's telemetry records.
find_package(nlohmann_json 3 REQUIRED)
bimanual_module(bimanual_firmware_report
  SOURCES src/run_summary.cpp src/csv_log.cpp src/motion_watch.cpp src/summary.cpp
  PUBLIC bimanual_firmware_loop PRIVATE nlohmann_json::nlohmann_json)
