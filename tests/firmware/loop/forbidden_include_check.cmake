# Compiles one probe per forbidden header with the loop core's include path and expects each to
# fail with the loop core's message: the build-time check (cmake/BimanualLayering.cmake) is armed.
# Arguments: -DCXX=... -DINCLUDES=a|b|c -DHEADERS=h1|h2. The probes come from stdin: no file
# is written.
string(REPLACE "|" ";" includes "${INCLUDES}")
string(REPLACE "|" ";" headers "${HEADERS}")
set(flags "")
foreach(dir ${includes})
  list(APPEND flags "-I${dir}")
endforeach()
foreach(header ${headers})
  execute_process(COMMAND printf "#include <${header}>\\n"
    COMMAND ${CXX} -std=c++20 -fsyntax-only ${flags} -x c++ -
    RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
  if(rc EQUAL 0 OR NOT err MATCHES "must not include <")
    message(FATAL_ERROR "including <${header}> with the loop core's include path did not fail "
      "with the loop core's message (rc ${rc}):\n${err}")
  endif()
  message(STATUS "<${header}>: refused")
endforeach()
