# bimanual_host_console: what the operator's page may send (page_protocol) and what it is shown
# (scene: the robot placed by the controller's model); bimanual_console: the HTTP/WebSocket server
# and DDS bridge (Boost.Beast), serving web/ and three.js (Debian's libjs-three).
find_package(nlohmann_json 3 REQUIRED)
find_package(Boost 1.74 REQUIRED)
bimanual_module(bimanual_host_console SOURCES src/page_protocol.cpp src/scene.cpp src/access.cpp
  PUBLIC bimanual_firmware_loop bimanual_firmware_config bimanual_control_model bimanual_msgs
  PRIVATE bimanual_firmware_run bimanual_firmware_remote nlohmann_json::nlohmann_json)

add_executable(bimanual_console bimanual_console.cpp web_server.cpp bridge.cpp)
target_link_libraries(bimanual_console PRIVATE bimanual_host_console bimanual_firmware_telemetry
  bimanual_firmware_cli Boost::headers nlohmann_json::nlohmann_json Threads::Threads
  OpenSSL::SSL OpenSSL::Crypto bimanual_warnings)
# The page's files: <prefix>/share/bimanual/console next to an installed binary, else the source
# tree's web/ (a build).
target_compile_definitions(bimanual_console PRIVATE
  BIMANUAL_CONSOLE_SOURCE_WEB_DIR="${CMAKE_CURRENT_SOURCE_DIR}/web")
install(TARGETS bimanual_console RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY web/ DESTINATION ${CMAKE_INSTALL_DATADIR}/bimanual/console)
# GCC 12 reports a potential null dereference inside Asio's scheduler (a system header) once it is
# inlined here; the warning is about Boost's code, not this file's.
set_source_files_properties(web_server.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
