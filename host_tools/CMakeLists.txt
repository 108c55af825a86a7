# Host tools (bimanual_*): command-line programs for users and CI. One fragment <tool>.cmake each.
file(GLOB BIMANUAL_TOOL_FRAGMENTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(fragment ${BIMANUAL_TOOL_FRAGMENTS})
  include(${fragment})
endforeach()
