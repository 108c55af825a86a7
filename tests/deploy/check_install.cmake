# Installs the build BUILD_DIR into a temporary directory of its own (mktemp -d, removed at the end
# whatever the outcome) and checks the layout (cmake/BimanualInstall.cmake):
#   - relative CMAKE_INSTALL_SYSCONFDIR (dev builds): `cmake --install BUILD --prefix WORK/prefix`,
#     a fully relocated install whose programs run with their installed configuration;
#   - absolute one (/etc, the control-computer preset): `DESTDIR=WORK/root cmake --install BUILD`,
#     what CPack and Debian packaging do, so that nothing is written to the real /etc.
# Then: every expected file, the generated bimanual.yaml (the repository's, robot.urdf made the
# installed absolute path), the unit's paths, and a run of installed programs.
cmake_minimum_required(VERSION 3.25)

set(errors "")
macro(fail text)
  string(APPEND errors "  ${text}\n")
endmacro()

execute_process(COMMAND mktemp -d -t bimanual_deploy.XXXXXX RESULT_VARIABLE rc
  OUTPUT_VARIABLE WORK_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT rc EQUAL 0 OR NOT IS_DIRECTORY "${WORK_DIR}")
  message(FATAL_ERROR "deploy: mktemp -d failed (${rc})")
endif()
function(abort text)  # removes the temporary install, then fails
  file(REMOVE_RECURSE "${WORK_DIR}")
  message(FATAL_ERROR "${text}")
endfunction()
if(IS_ABSOLUTE "${SYSCONFDIR}")
  set(root "${WORK_DIR}/root")
  set(prefix "${PREFIX}")
  set(install_command ${CMAKE_COMMAND} -E env DESTDIR=${root} ${CMAKE_COMMAND} --install ${BUILD_DIR})
else()
  set(root "")
  set(prefix "${WORK_DIR}/prefix")
  set(install_command ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
endif()
message(STATUS "deploy: ${install_command}")
execute_process(COMMAND ${install_command} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  abort("cmake --install failed (${rc}):\n${out}\n${err}")
endif()

function(full out dir)  # where install(DESTINATION dir) puts files of this install
  if(IS_ABSOLUTE "${dir}")
    set(${out} "${dir}" PARENT_SCOPE)
  else()
    set(${out} "${prefix}/${dir}" PARENT_SCOPE)
  endif()
endfunction()
full(bindir "${BINDIR}")
full(sharedir "${DATADIR}/bimanual")
full(docdir "${DATADIR}/doc/bimanual")
full(etcdir "${SYSCONFDIR}")
set(confdir "${etcdir}/bimanual")

# Files.
string(REPLACE "," ";" programs "${PROGRAMS}")
foreach(p ${programs})
  if(NOT EXISTS "${root}${bindir}/${p}" OR IS_DIRECTORY "${root}${bindir}/${p}")
    fail("missing program ${bindir}/${p}")
  endif()
endforeach()
foreach(f "${sharedir}/robots/panda/panda.urdf" "${sharedir}/robots/panda/SOURCES.md"
          "${sharedir}/robots/panda/LICENSE.franka_ros"
          "${sharedir}/tools/compare_cyclictest.sh" "${confdir}/bimanual.yaml"
          "${confdir}/fic.yaml" "${confdir}/cyclonedds-loopback.xml" "${etcdir}/default/bimanual-fw"
          "${prefix}/lib/systemd/system/bimanual-fw.service" "${docdir}/README.md"
          "${docdir}/copyright" "${docdir}/realtime_setup.md")
  if(NOT EXISTS "${root}${f}")
    fail("missing file ${f}")
  endif()
endforeach()
file(GLOB repo_yaml RELATIVE "${SOURCE_DIR}/config" "${SOURCE_DIR}/config/*.yaml")
foreach(f ${repo_yaml})
  if(NOT EXISTS "${root}${confdir}/${f}")
    fail("config/${f} not installed to ${confdir}")
  endif()
endforeach()
if(NOT IS_SYMLINK "${root}${sharedir}/config")
  fail("${sharedir}/config is not a symbolic link to ${confdir}")
else()
  file(READ_SYMLINK "${root}${sharedir}/config" link)
  if(NOT IS_ABSOLUTE "${link}")
    get_filename_component(link "${sharedir}/${link}" ABSOLUTE)
  endif()
  if(NOT link STREQUAL confdir)
    fail("${sharedir}/config points to ${link}, not ${confdir}")
  endif()
endif()

# bimanual.yaml: the repository's file but for the header and robot.urdf.
set(urdf "${sharedir}/robots/panda/panda.urdf")
if(EXISTS "${root}${confdir}/bimanual.yaml")
  file(READ "${root}${confdir}/bimanual.yaml" installed)
  file(READ "${SOURCE_DIR}/config/bimanual.yaml" repo)
  if(NOT installed MATCHES "\n  urdf: ${urdf}[ \n]")
    fail("installed bimanual.yaml does not name ${urdf} as robot.urdf")
  endif()
  # Normalise robot.urdf in both; then the installed file must be comment lines + the repo file.
  string(REGEX REPLACE "\n  urdf:[ ]*[^ #\n]+" "\n  urdf: X" body "${installed}")
  string(REGEX REPLACE "\n  urdf:[ ]*[^ #\n]+" "\n  urdf: X" repo "${repo}")
  string(LENGTH "${body}" n_body)
  string(LENGTH "${repo}" n_repo)
  math(EXPR n_header "${n_body} - ${n_repo}")
  set(header "")
  set(rest "")
  if(n_header GREATER_EQUAL 0)
    string(SUBSTRING "${body}" 0 ${n_header} header)
    string(SUBSTRING "${body}" ${n_header} -1 rest)
  endif()
  if(NOT rest STREQUAL repo OR NOT header MATCHES "^(#[^\n]*\n)*$")
    fail("installed bimanual.yaml differs from config/bimanual.yaml beyond robot.urdf")
  endif()
endif()

# The unit and the environment file: installed paths, nothing left unsubstituted.
foreach(f "${prefix}/lib/systemd/system/bimanual-fw.service" "${etcdir}/default/bimanual-fw")
  if(EXISTS "${root}${f}")
    file(READ "${root}${f}" text)
    if(text MATCHES "@[A-Z_]+@")
      fail("${f} has an unsubstituted @VARIABLE@")
    endif()
  endif()
endforeach()
if(EXISTS "${root}${prefix}/lib/systemd/system/bimanual-fw.service")
  file(READ "${root}${prefix}/lib/systemd/system/bimanual-fw.service" unit)
  foreach(line "ExecStart=${bindir}/bimanual_fw $BIMANUAL_FW_ARGS"
               "EnvironmentFile=${etcdir}/default/bimanual-fw" "LimitRTPRIO=95"
               "LimitMEMLOCK=infinity" "Restart=no")
    string(FIND "${unit}" "\n${line}\n" at)
    if(at LESS 0)
      fail("bimanual-fw.service lacks the line '${line}'")
    endif()
  endforeach()
endif()

# systemd's own check of the unit, on a copy whose ExecStart= points into the install tree (with
# DESTDIR the real path does not exist on this machine).
find_program(SYSTEMD_ANALYZE systemd-analyze)
if(SYSTEMD_ANALYZE AND EXISTS "${root}${prefix}/lib/systemd/system/bimanual-fw.service")
  string(REPLACE "ExecStart=${bindir}/" "ExecStart=${root}${bindir}/" verify_unit "${unit}")
  file(WRITE "${WORK_DIR}/verify/bimanual-fw.service" "${verify_unit}")
  execute_process(COMMAND ${SYSTEMD_ANALYZE} verify "${WORK_DIR}/verify/bimanual-fw.service"
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT "${out}${err}" STREQUAL "")
    fail("systemd-analyze verify bimanual-fw.service (rc ${rc}): ${out}${err}")
  endif()
else()
  message(STATUS "deploy: systemd-analyze not found, unit checked for its key lines only")
endif()

# The installed programs run from the install tree.
function(run_installed name expect)
  if(NOT "${name}" IN_LIST programs)
    return()
  endif()
  execute_process(COMMAND "${root}${bindir}/${name}" ${ARGN} RESULT_VARIABLE rc
    OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 60)
  if(NOT "${out}${err}" MATCHES "${expect}")
    string(APPEND errors "  installed ${name} ${ARGN}: rc ${rc}, output lacks '${expect}':\n${out}${err}\n")
    set(errors "${errors}" PARENT_SCOPE)
  endif()
endfunction()
run_installed(bimanual_fw "usage: bimanual_fw" --help)
run_installed(bimanual_model "\"gravity\"" --urdf "${root}${urdf}" --q "0 0 0 -1.5 0 1.5 0.7")
run_installed(bimanual_latency "Max: +[0-9]+" --loops 20 --priority 0 --no-mlock)

if(errors)
  abort("install layout (${install_command}):\n${errors}")
endif()
file(REMOVE_RECURSE "${WORK_DIR}")
message(STATUS "deploy: install layout complete")
