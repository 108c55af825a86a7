# The README's layout table and docs/architecture.md match the CMake targets and their
# dependencies (cmake/BimanualModule.cmake records them at configure time).
add_test(NAME docs_layout_matches_cmake
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/layout_check.py ${PROJECT_SOURCE_DIR}
          ${PROJECT_BINARY_DIR}/layout_modules.txt)
set_tests_properties(docs_layout_matches_cmake PROPERTIES LABELS "unit;docs" TIMEOUT 60)
