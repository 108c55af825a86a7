# bimanual_plot: CSV -> PNG (Debian python3-matplotlib via /usr/bin/python3). Installed as a
# program; a copy next to the other tools in the build tree lets it run before installing.
install(PROGRAMS ${CMAKE_CURRENT_SOURCE_DIR}/bimanual_plot.py DESTINATION ${CMAKE_INSTALL_BINDIR}
  RENAME bimanual_plot)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/bimanual_plot.py ${PROJECT_BINARY_DIR}/host_tools/bimanual_plot
  COPYONLY FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
  WORLD_READ WORLD_EXECUTE)
