# bimanual_module(NAME [SOURCES src/...] [PUBLIC deps...] [PRIVATE deps...])
# One folder, one target: a static library of the folder's src/*.cpp (an INTERFACE library when it
# has none), whose headers are the folder's include/. Dependencies are stated where the target is;
# the README's layout table and docs/architecture.md list them and must be kept in step.
function(bimanual_module name)
  cmake_parse_arguments(M "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  # Recorded for the layout check (tests/docs): folder, target and its direct dependencies.
  file(RELATIVE_PATH folder ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  string(JOIN "," public ${M_PUBLIC})
  string(JOIN "," private ${M_PRIVATE})
  set_property(GLOBAL APPEND PROPERTY BIMANUAL_MODULES "${folder}/|${name}|${public}|${private}")
  if(M_SOURCES)
    add_library(${name} STATIC ${M_SOURCES})
    target_include_directories(${name} PUBLIC
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(${name} PUBLIC ${M_PUBLIC} PRIVATE ${M_PRIVATE} bimanual_warnings)
    set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(${name} INTERFACE ${M_PUBLIC})
  endif()
endfunction()

# Writes every module recorded above to build/<preset>/layout_modules.txt, one per line:
# folder/|target|public,deps|private,deps.
function(bimanual_write_module_list)
  get_property(modules GLOBAL PROPERTY BIMANUAL_MODULES)
  string(JOIN "\n" text ${modules})
  file(WRITE ${PROJECT_BINARY_DIR}/layout_modules.txt "${text}\n")
endfunction()
