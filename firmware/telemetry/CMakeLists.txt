# bimanual_firmware_telemetry: telemetry and commands over Cyclone DDS (C API): a publisher thread that
# drains the loop's TelemetryRings, a command subscriber that validates what it takes.
# Types in IDL (idl/), compiled by idlc; names follow ROS 2 on DDS (docs/telemetry.md).
idlc_generate(TARGET bimanual_msgs_idl
  FILES ${CMAKE_CURRENT_SOURCE_DIR}/idl/bimanual_msgs.idl
  DEFAULT_EXTENSIBILITY final)
add_library(bimanual_msgs STATIC)
target_link_libraries(bimanual_msgs PRIVATE bimanual_msgs_idl PUBLIC CycloneDDS::ddsc)
target_include_directories(bimanual_msgs PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
add_dependencies(bimanual_msgs bimanual_msgs_idl_generate)

# The loopback-only configuration is compiled into every binary so that running without
# CYCLONEDDS_URI never falls back to a real interface; the XML file stays the single source.
set(BIMANUAL_LOOPBACK_XML ${PROJECT_SOURCE_DIR}/config/cyclonedds-loopback.xml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${BIMANUAL_LOOPBACK_XML})
file(READ ${BIMANUAL_LOOPBACK_XML} BIMANUAL_LOOPBACK_XML_TEXT)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/bimanual_loopback_config.hpp
  CONTENT "// Generated from config/cyclonedds-loopback.xml by firmware/telemetry/CMakeLists.txt.\n#pragma once\ninline constexpr const char* kBimanualLoopbackConfigXml = R\"xml(@BIMANUAL_LOOPBACK_XML_TEXT@)xml\";\n"
  @ONLY)

bimanual_module(bimanual_firmware_telemetry
  SOURCES src/telemetry_dds.cpp src/telemetry_publisher.cpp src/commands_subscriber.cpp
    src/remote_device_link.cpp src/dds_security.cpp src/security_monitor.cpp
  PUBLIC bimanual_firmware_loop bimanual_firmware_remote bimanual_firmware_cli bimanual_msgs
    CycloneDDS::ddsc Threads::Threads
  PRIVATE bimanual_firmware_config OpenSSL::Crypto)
target_include_directories(bimanual_firmware_telemetry PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
install(FILES ${BIMANUAL_LOOPBACK_XML} DESTINATION ${CMAKE_INSTALL_SYSCONFDIR}/bimanual)
