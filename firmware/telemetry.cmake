# bimanual_telemetry: telemetry and command plumbing of the firmware over Cyclone DDS (C API).
# Types in IDL (firmware/idl), compiled by idlc; SPSC rings between the RT thread and the DDS
# threads. DDS lives here and in host_tools only, never in control.

# bimanual_msgs: the idlc-generated C types (names follow ROS 2 on DDS, docs/telemetry.md).
idlc_generate(TARGET bimanual_msgs_idl
  FILES ${CMAKE_CURRENT_LIST_DIR}/idl/bimanual_msgs.idl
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
  CONTENT "// Generated from config/cyclonedds-loopback.xml by firmware/telemetry.cmake.\n#pragma once\ninline constexpr const char* kBimanualLoopbackConfigXml = R\"xml(@BIMANUAL_LOOPBACK_XML_TEXT@)xml\";\n"
  @ONLY)

add_library(bimanual_telemetry STATIC
  ${CMAKE_CURRENT_LIST_DIR}/src/telemetry_types.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/telemetry_dds.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/telemetry_publisher.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/commands_validation.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/commands_subscriber.cpp)
add_library(bimanual::telemetry ALIAS bimanual_telemetry)
target_include_directories(bimanual_telemetry
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_LIST_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
find_package(Threads REQUIRED)
target_link_libraries(bimanual_telemetry PUBLIC bimanual_msgs CycloneDDS::ddsc Threads::Threads
 
  PRIVATE bimanual_warnings)

install(FILES ${BIMANUAL_LOOPBACK_XML} DESTINATION ${CMAKE_INSTALL_SYSCONFDIR}/bimanual)
