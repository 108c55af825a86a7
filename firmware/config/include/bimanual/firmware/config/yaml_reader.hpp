// Init-time configuration reading on top of yaml-cpp, with errors a user can act on: every error
// names the file, the line and column, and the full key path ("seiko.weights.posture: expected a
// number in [0, inf), got 'abc'"). Unknown keys are errors too, so a typo never silently leaves a
// default in place. Never used in the real-time loop.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <string>

namespace bimanual::firmware {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ConfigNode {
 public:
  ConfigNode(YAML::Node node, std::string file, std::string path)
      : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

  // Parses `path`; throws ConfigError naming the file (and line) on a syntax error.
  static ConfigNode loadFile(const std::string& path);
  static ConfigNode loadString(const std::string& yaml, const std::string& source_name);

  bool has(const std::string& key) const;
  ConfigNode child(const std::string& key) const;  // required mapping
  const YAML::Node& raw() const { return node_; }
  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }

  static constexpr double kInf = std::numeric_limits<double>::infinity();
  double number(const std::string& key, double min = -kInf, double max = kInf) const;
  double numberOr(const std::string& key, double fallback, double min = -kInf,
                  double max = kInf) const;
  int integer(const std::string& key, int min, int max) const;
  int integerOr(const std::string& key, int fallback, int min, int max) const;
  // Any integer in [0, 2^64) (seeds).
  std::uint64_t unsignedInteger(const std::string& key) const;
  std::uint64_t unsignedIntegerOr(const std::string& key, std::uint64_t fallback) const;
  bool boolean(const std::string& key) const;
  bool booleanOr(const std::string& key, bool fallback) const;
  std::string string(const std::string& key) const;
  std::string stringOr(const std::string& key, const std::string& fallback) const;
  // A fixed-length list of numbers, each in [min, max].
  template <int N>
  Eigen::Matrix<double, N, 1> vector(const std::string& key, double min = -kInf,
                                     double max = kInf) const {
    Eigen::Matrix<double, N, 1> v;
    readVector(key, N, v.data(), min, max);
    return v;
  }
  template <int N>
  Eigen::Matrix<double, N, 1> vectorOr(const std::string& key,
                                       const Eigen::Matrix<double, N, 1>& fallback,
                                       double min = -kInf, double max = kInf) const {
    return has(key) ? vector<N>(key, min, max) : fallback;
  }

  // Throws if the mapping has a key not in `allowed`.
  void rejectUnknownKeys(std::initializer_list<const char*> allowed) const;

  // "file:line:col: path.key: " prefix for messages about `key` (or this node when empty).
  std::string where(const std::string& key = "") const;

 private:
  YAML::Node get(const std::string& key) const;  // required scalar/sequence
  void readVector(const std::string& key, int n, double* out, double min, double max) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
};

}  // namespace bimanual::firmware
