# bimanual_campaign: N randomized variants of a scenario through bimanual_fw --fast, with and
# without SEIKO, in parallel processes; a table and a figure (docs/campaign.md). Debian's
# python3-yaml and python3-matplotlib via /usr/bin/python3. Installed as a program; a copy in the
# build tree's host_tools/ finds bimanual_fw in ../firmware.
install(PROGRAMS ${CMAKE_CURRENT_SOURCE_DIR}/bimanual_campaign.py DESTINATION ${CMAKE_INSTALL_BINDIR}
  RENAME bimanual_campaign)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/bimanual_campaign.py
  ${PROJECT_BINARY_DIR}/host_tools/bimanual_campaign COPYONLY FILE_PERMISSIONS OWNER_READ
  OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
