# Install layout and Debian package (CPack) of the controller. Included last by the top-level
# CMakeLists.txt, so every target and every other install() rule exists already.
#
# Layout (prefix /usr for the control-computer preset, which also sets CMAKE_INSTALL_SYSCONFDIR
# to /etc as debhelper does; GNUInstallDirs would otherwise install "etc" as /usr/etc):
#   bin/                              bimanual_fw and the host tools (each program installs itself
#                                     in its own fragment; checked here, not repeated)
#   share/bimanual/robots/            the robot description (robots/ of the source tree)
#   <etc>/bimanual/scenarios/         the scenarios (config/scenarios)
#   share/bimanual/tools/             compare_cyclictest.sh (bimanual_latency vs cyclictest)
#   share/bimanual/config -> <etc>/bimanual   so scenarios' ../config/bimanual.yaml resolves
#   <etc>/bimanual/                   configuration: bimanual.yaml (generated, see below), the other
#                                     config/*.yaml; cyclonedds-loopback.xml (installed by
#                                     firmware/telemetry/CMakeLists.txt)
#   <etc>/default/bimanual-fw         the firmware's command line for the systemd unit
#   lib/systemd/system/bimanual-fw.service
#   share/doc/bimanual/               README.md, docs/*.md, copyright
#
# config/bimanual.yaml names the URDF relative to itself (../robots/panda/panda.urdf), which is
# wrong once installed to /etc/bimanual. The installed copy is generated at install time by
# firmware/deploy/install_generated.cmake: the same file with robot.urdf replaced by the installed
# URDF's absolute path (using the prefix of that install, so `--prefix DIR` and CPack both work).
# The repository file stays the single source of every value.

set(BIMANUAL_INSTALL_SHAREDIR ${CMAKE_INSTALL_DATADIR}/bimanual)
set(BIMANUAL_INSTALL_CONFDIR ${CMAKE_INSTALL_SYSCONFDIR}/bimanual)
set(BIMANUAL_INSTALL_DOCDIR ${CMAKE_INSTALL_DATADIR}/doc/bimanual)

if(CMAKE_INSTALL_PREFIX STREQUAL "/usr" AND NOT IS_ABSOLUTE "${CMAKE_INSTALL_SYSCONFDIR}")
  message(WARNING "CMAKE_INSTALL_PREFIX is /usr but CMAKE_INSTALL_SYSCONFDIR is relative "
    "('${CMAKE_INSTALL_SYSCONFDIR}'): the configuration would be installed to /usr/etc/bimanual. "
    "Configure with -DCMAKE_INSTALL_SYSCONFDIR=/etc (the control-computer preset does).")
endif()

# The programs: installed by their own fragments; warn when one of them lost its rule's target.
set(BIMANUAL_INSTALLED_PROGRAMS bimanual_fw bimanual_model bimanual_record bimanual_teleop
  bimanual_can_decode bimanual_can_emulator bimanual_latency)
foreach(program ${BIMANUAL_INSTALLED_PROGRAMS})
  if(NOT TARGET ${program})
    message(STATUS "bimanual install: no target ${program} in this build, not installed")
  endif()
endforeach()

# Robot description and scenarios.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/robots/ DESTINATION ${BIMANUAL_INSTALL_SHAREDIR}/robots)
# The scenarios are configuration (a site edits them), next to the system configuration they name
# as ../bimanual.yaml.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/config/scenarios/
  DESTINATION ${CMAKE_INSTALL_SYSCONFDIR}/bimanual/scenarios)

# The latency comparison with cyclictest, to check a control computer's real-time setup in place
# (docs/realtime_setup.md, section 7).
install(PROGRAMS ${PROJECT_SOURCE_DIR}/tests/latency/compare_cyclictest.sh
  DESTINATION ${BIMANUAL_INSTALL_SHAREDIR}/tools)

# Configuration: every config/*.yaml but bimanual.yaml as it is (they name no paths);
# bimanual.yaml, the unit and /etc/default/bimanual-fw are generated at install time.
file(GLOB BIMANUAL_CONFIG_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/config/*.yaml)
list(FILTER BIMANUAL_CONFIG_FILES EXCLUDE REGEX "/bimanual\\.yaml$")
install(FILES ${BIMANUAL_CONFIG_FILES} DESTINATION ${BIMANUAL_INSTALL_CONFDIR})
install(CODE "
  set(BIMANUAL_SOURCE_DIR \"${PROJECT_SOURCE_DIR}\")
  set(BIMANUAL_BINDIR \"${CMAKE_INSTALL_BINDIR}\")
  set(BIMANUAL_DATADIR \"${CMAKE_INSTALL_DATADIR}\")
  set(BIMANUAL_SYSCONFDIR \"${CMAKE_INSTALL_SYSCONFDIR}\")")
install(SCRIPT ${PROJECT_SOURCE_DIR}/firmware/deploy/install_generated.cmake)

# Documentation (Debian names the license file "copyright").
file(GLOB BIMANUAL_DOC_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/*.md)
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${BIMANUAL_DOC_FILES}
  DESTINATION ${BIMANUAL_INSTALL_DOCDIR})
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE DESTINATION ${BIMANUAL_INSTALL_DOCDIR} RENAME copyright)

# ---- Debian package: cpack -G DEB in the build directory (README / docs/realtime_setup.md) ----
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME bimanual)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "the bimanual controller authors")
set(CPACK_PACKAGE_CONTACT "bimanual controller maintainers <bimanual@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "collaborative bimanual manipulation controller (Task-Space SEIKO + FIC)")
string(CONCAT CPACK_PACKAGE_DESCRIPTION
  "The 1 kHz real-time controller for two torque-controlled Franka Panda arms holding one object,\n"
  "teleoperated through two haptic devices: firmware (bimanual_fw) with its systemd unit,\n"
  "host tools, the robot description and the configuration under /etc/bimanual.")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGING_INSTALL_PREFIX ${CMAKE_INSTALL_PREFIX})
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_HOMEPAGE "https://localhost/bimanual")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
# Runtime dependencies: computed by dpkg-shlibdeps from the ELF files (exact, versioned); the
# explicit list is the same set checked by hand on Debian 12 (dpkg -S of the libraries the
# binaries link, ldd) and is used only where dpkg-shlibdeps is missing.
find_program(BIMANUAL_DPKG_SHLIBDEPS dpkg-shlibdeps)
if(BIMANUAL_DPKG_SHLIBDEPS)
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
else()
  string(CONCAT CPACK_DEBIAN_PACKAGE_DEPENDS
    "libc6, libstdc++6, libgcc-s1, liburdfdom-model3.0, libconsole-bridge1.0, libtinyxml2.6.2v5, "
    "libode8, libyaml-cpp0.7, libddsc0debian")
endif()
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3, python3-matplotlib")  # bimanual_plot
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "rt-tests, cyclonedds-tools, linux-image-rt-amd64")
# Files under /etc are conffiles: dpkg keeps the site's edits on upgrade.
if(IS_ABSOLUTE "${CMAKE_INSTALL_SYSCONFDIR}")
  set(BIMANUAL_CONFFILES "${CMAKE_INSTALL_SYSCONFDIR}/bimanual/bimanual.yaml\n")
  foreach(f ${BIMANUAL_CONFIG_FILES} ${PROJECT_SOURCE_DIR}/config/cyclonedds-loopback.xml)
    get_filename_component(name ${f} NAME)
    string(APPEND BIMANUAL_CONFFILES "${CMAKE_INSTALL_SYSCONFDIR}/bimanual/${name}\n")
  endforeach()
  string(APPEND BIMANUAL_CONFFILES "${CMAKE_INSTALL_SYSCONFDIR}/default/bimanual-fw\n")
  file(WRITE ${CMAKE_BINARY_DIR}/deb/conffiles "${BIMANUAL_CONFFILES}")
  set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${CMAKE_BINARY_DIR}/deb/conffiles)
endif()
include(CPack)
