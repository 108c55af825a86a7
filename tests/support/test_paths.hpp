// Paths the tests use to reach the shipped robot description, configuration and test data.
#pragma once

#include <string>

namespace bimanual::test {
inline std::string sourcePath(const std::string& relative) {
  return std::string(BIMANUAL_SOURCE_DIR) + "/" + relative;
}
inline std::string dataPath(const std::string& relative) {
  return std::string(BIMANUAL_TEST_DATA_DIR) + "/" + relative;
}
inline std::string pandaUrdf() { return sourcePath("robots/panda/panda.urdf"); }
}  // namespace bimanual::test
