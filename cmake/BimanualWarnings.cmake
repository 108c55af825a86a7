# bimanual_warnings: an interface target that carries the project's warning flags.
add_library(bimanual_warnings INTERFACE)
target_compile_options(bimanual_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
  -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
if(BIMANUAL_WARNINGS_AS_ERRORS)
  target_compile_options(bimanual_warnings INTERFACE -Werror)
endif()
