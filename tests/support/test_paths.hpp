// Paths the tests use to reach the shipped robot description, configuration and test data, and
// reading a file's text.
#pragma once

#include <fstream>
#include <sstream>
#include <string>

namespace bimanual::test {
inline std::string sourcePath(const std::string& relative) {
  return std::string(BIMANUAL_SOURCE_DIR) + "/" + relative;
}
inline std::string dataPath(const std::string& relative) {
  return std::string(BIMANUAL_TEST_DATA_DIR) + "/" + relative;
}
inline std::string pandaUrdf() { return sourcePath("robots/panda/panda.urdf"); }

// The whole text of the file at `path` ("" when it cannot be read).
inline std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace bimanual::test
