# deploy: `cmake --install` of this build into a temporary directory of its own, then the expected
# layout and a run of the installed programs (check_install.cmake). Needs the installable targets
# built (a full build); cheap otherwise. The .deb itself is built by cpack, outside ctest (slow).
set(BIMANUAL_EXPECTED_PROGRAMS)
foreach(program bimanual_fw bimanual_model bimanual_record bimanual_teleop bimanual_can_decode
                bimanual_can_emulator bimanual_latency)
  if(TARGET ${program})
    list(APPEND BIMANUAL_EXPECTED_PROGRAMS ${program})
  endif()
endforeach()
if(EXISTS ${PROJECT_SOURCE_DIR}/host_tools/plot/bimanual_plot.py)
  list(APPEND BIMANUAL_EXPECTED_PROGRAMS bimanual_plot)
endif()
string(REPLACE ";" "," BIMANUAL_EXPECTED_PROGRAMS "${BIMANUAL_EXPECTED_PROGRAMS}")
add_test(NAME deploy_install
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${CMAKE_BINARY_DIR}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DPREFIX=${CMAKE_INSTALL_PREFIX}
    -DBINDIR=${CMAKE_INSTALL_BINDIR}
    -DDATADIR=${CMAKE_INSTALL_DATADIR}
    -DSYSCONFDIR=${CMAKE_INSTALL_SYSCONFDIR}
    -DPROGRAMS=${BIMANUAL_EXPECTED_PROGRAMS}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_install.cmake)
set_tests_properties(deploy_install PROPERTIES LABELS deploy TIMEOUT 300)
