# firmware: the real-time control loop and everything around it (telemetry, commands, scenarios).
# Each part is a fragment firmware/<part>.cmake (telemetry.cmake, loop.cmake, ...), globbed here so
# that parts can be added without editing this file.
file(GLOB BIMANUAL_FIRMWARE_FRAGMENTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
list(SORT BIMANUAL_FIRMWARE_FRAGMENTS)
foreach(fragment ${BIMANUAL_FIRMWARE_FRAGMENTS})
  include(${fragment})
endforeach()
