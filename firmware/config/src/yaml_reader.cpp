#include "bimanual/firmware/config/yaml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

namespace bimanual::firmware {
namespace {

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  return "a mapping";
}

std::string range(double min, double max) {
  std::ostringstream s;
  s << "[" << min << ", " << max << "]";
  return s.str();
}

std::string at(const std::string& file, const YAML::Mark& mark) {
  return file + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

// yaml-cpp keeps both entries of a key written twice in one mapping, and a lookup finds only the
// first: the second would be ignored without a word. A duplicate is an error, naming both lines.
void rejectDuplicateKeys(const YAML::Node& node, const std::string& file, const std::string& path) {
  if (node.IsSequence()) {
    for (const YAML::Node& item : node) rejectDuplicateKeys(item, file, path);
    return;
  }
  if (!node.IsMap()) return;
  std::vector<std::pair<std::string, int>> seen;
  for (const auto& kv : node) {
    const std::string key = kv.first.Scalar();
    for (const auto& [name, line] : seen) {
      if (name == key) {
        throw ConfigError(at(file, kv.first.Mark()) + ": " + join(path, key) +
                          ": key given twice (first at line " + std::to_string(line + 1) + ")");
      }
    }
    seen.emplace_back(key, kv.first.Mark().line);
    rejectDuplicateKeys(kv.second, file, join(path, key));
  }
}

YAML::Node checked(const YAML::Node& root, const std::string& file) {
  rejectDuplicateKeys(root, file, "");
  return root;
}

// yaml-cpp takes a NUL byte into a scalar, and a path holding one is cut there wherever it is
// used as a C string (found by fuzz_config_system: an error message cut before the reason). A
// configuration is YAML text: a NUL is refused at its line and column.
void refuseNul(const std::string& text, const std::string& file) {
  const auto nul = text.find('\0');
  if (nul == std::string::npos) return;
  const auto line_start = text.rfind('\n', nul);
  const auto line = std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(nul), '\n');
  const auto column = line_start == std::string::npos ? nul : nul - line_start - 1;
  throw ConfigError(file + ":" + std::to_string(line + 1) + ":" + std::to_string(column + 1) +
                    ": a NUL byte: a configuration file is YAML text");
}

ConfigNode parse(const std::string& text, const std::string& source_name) {
  refuseNul(text, source_name);
  try {
    return ConfigNode(checked(YAML::Load(text), source_name), source_name, "");
  } catch (const YAML::Exception& e) {
    throw ConfigError(source_name + ":" + std::to_string(e.mark.line + 1) + ":" +
                      std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
  }
}

}  // namespace

ConfigNode ConfigNode::loadFile(const std::string& path) {
  // A directory opens as a stream and fails on the first read, which yaml-cpp reported as a bare
  // "basic_filebuf::underflow error" without the path (found by fuzz_config_scenario: system: .).
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw ConfigError(path + ": is a directory, not a configuration file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open configuration file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse(text.str(), path);
}

ConfigNode ConfigNode::loadString(const std::string& yaml, const std::string& source_name) {
  return parse(yaml, source_name);
}

std::string ConfigNode::where(const std::string& key) const {
  // yaml-cpp's Node::operator= writes through to the referenced node: use reset() to rebind, and
  // const access so that looking a key up never inserts it.
  const YAML::Node& self = node_;
  YAML::Node at;
  at.reset(self);
  if (!key.empty() && self.IsMap() && self[key]) at.reset(self[key]);
  std::string prefix = file_;
  const YAML::Mark mark = at.Mark();
  if (mark.line >= 0) {
    prefix += ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
  }
  const std::string name = key.empty() ? path_ : join(path_, key);
  return prefix + ": " + (name.empty() ? "<top level>" : name) + ": ";
}

bool ConfigNode::has(const std::string& key) const {
  const YAML::Node& self = node_;
  return self.IsMap() && self[key].IsDefined() && !self[key].IsNull();
}

YAML::Node ConfigNode::get(const std::string& key) const {
  if (!node_.IsMap()) throw ConfigError(where() + "expected a mapping, got " + describe(node_));
  const YAML::Node& self = node_;
  YAML::Node value = self[key];
  if (!value.IsDefined() || value.IsNull())
    throw ConfigError(where() + "missing key '" + key + "'");
  return value;
}

ConfigNode ConfigNode::child(const std::string& key) const {
  YAML::Node value = get(key);
  if (!value.IsMap()) throw ConfigError(where(key) + "expected a mapping, got " + describe(value));
  return ConfigNode(value, file_, join(path_, key));
}

double ConfigNode::number(const std::string& key, double min, double max) const {
  YAML::Node value = get(key);
  double x = 0.0;
  if (!value.IsScalar() || !YAML::convert<double>::decode(value, x) || !std::isfinite(x)) {
    throw ConfigError(where(key) + "expected a finite number, got " + describe(value));
  }
  if (x < min || x > max) {
    throw ConfigError(where(key) + "value " + value.Scalar() + " outside " + range(min, max));
  }
  return x;
}

double ConfigNode::numberOr(const std::string& key, double fallback, double min, double max) const {
  return has(key) ? number(key, min, max) : fallback;
}

int ConfigNode::integer(const std::string& key, int min, int max) const {
  YAML::Node value = get(key);
  int x = 0;
  if (!value.IsScalar() || !YAML::convert<int>::decode(value, x)) {
    throw ConfigError(where(key) + "expected an integer, got " + describe(value));
  }
  if (x < min || x > max) {
    throw ConfigError(where(key) + "value " + value.Scalar() + " outside " + range(min, max));
  }
  return x;
}

int ConfigNode::integerOr(const std::string& key, int fallback, int min, int max) const {
  return has(key) ? integer(key, min, max) : fallback;
}

std::uint64_t ConfigNode::unsignedInteger(const std::string& key) const {
  YAML::Node value = get(key);
  std::uint64_t x = 0;
  if (!value.IsScalar() || !YAML::convert<std::uint64_t>::decode(value, x)) {
    throw ConfigError(where(key) + "expected a non-negative integer, got " + describe(value));
  }
  return x;
}

std::uint64_t ConfigNode::unsignedIntegerOr(const std::string& key, std::uint64_t fallback) const {
  return has(key) ? unsignedInteger(key) : fallback;
}

bool ConfigNode::boolean(const std::string& key) const {
  YAML::Node value = get(key);
  bool x = false;
  if (!value.IsScalar() || !YAML::convert<bool>::decode(value, x)) {
    throw ConfigError(where(key) + "expected true or false, got " + describe(value));
  }
  return x;
}

bool ConfigNode::booleanOr(const std::string& key, bool fallback) const {
  return has(key) ? boolean(key) : fallback;
}

std::string ConfigNode::string(const std::string& key) const {
  YAML::Node value = get(key);
  if (!value.IsScalar())
    throw ConfigError(where(key) + "expected a string, got " + describe(value));
  return value.Scalar();
}

std::string ConfigNode::stringOr(const std::string& key, const std::string& fallback) const {
  return has(key) ? string(key) : fallback;
}

void ConfigNode::readVector(const std::string& key, int n, double* out, double min,
                            double max) const {
  YAML::Node value = get(key);
  if (!value.IsSequence() || static_cast<int>(value.size()) != n) {
    throw ConfigError(
        where(key) + "expected a list of " + std::to_string(n) + " numbers, got " +
        (value.IsSequence() ? std::to_string(value.size()) + " entries" : describe(value)));
  }
  for (int i = 0; i < n; ++i) {
    double x = 0.0;
    const YAML::Node item = value[static_cast<std::size_t>(i)];
    if (!item.IsScalar() || !YAML::convert<double>::decode(item, x) || !std::isfinite(x)) {
      throw ConfigError(where(key) + "entry " + std::to_string(i) +
                        ": expected a finite number, got " + describe(item));
    }
    if (x < min || x > max) {
      throw ConfigError(where(key) + "entry " + std::to_string(i) + " = " + item.Scalar() +
                        " outside " + range(min, max));
    }
    out[i] = x;
  }
}

void ConfigNode::rejectUnknownKeys(std::initializer_list<const char*> allowed) const {
  if (!node_.IsMap()) return;
  for (const auto& entry : node_) {
    const std::string key = entry.first.Scalar();
    bool known = false;
    for (const char* name : allowed) known = known || key == name;
    if (!known) {
      std::string list;
      for (const char* name : allowed) list += std::string(list.empty() ? "" : ", ") + name;
      throw ConfigError(where(key) + "unknown key '" + key + "' (known: " + list + ")");
    }
  }
}

}  // namespace bimanual::firmware
