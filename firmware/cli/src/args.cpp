#include "bimanual/firmware/cli/args.hpp"

#include <stdexcept>

#include "bimanual/firmware/cli/values.hpp"

namespace bimanual::cli {
namespace {

bool isNumber(const std::string& token) {
  try {
    anyNumber("", token);
    return true;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

bool isFlag(const std::string& token) {
  return token.size() > 1 && token.front() == '-' && !isNumber(token);
}

bool isHelp(const std::string& token) { return token == "-h" || token == "--help"; }

}  // namespace

Args::Args(int argc, const char* const* argv, std::vector<Flag> flags, bool takes_positional)
    : flags_(std::move(flags)) {
  for (int i = 1; i < argc; ++i) help_ = help_ || isHelp(argv[i]);
  if (!help_) parse(argc, argv, takes_positional);
}

const Flag* Args::find(const std::string& name) const {
  for (const Flag& f : flags_) {
    if (name == f.name) return &f;
  }
  return nullptr;
}

void Args::parse(int argc, const char* const* argv, bool takes_positional) {
  for (int i = 1; i < argc; ++i) {
    const std::string token = argv[i];
    if (!isFlag(token)) {
      if (!takes_positional) throw std::invalid_argument("unexpected argument '" + token + "'");
      positional_.push_back(token);
      continue;
    }
    const Flag* flag = find(token);
    if (flag == nullptr) throw std::invalid_argument("unknown option '" + token + "'");
    if (has(token)) throw std::invalid_argument(token + " is given twice");
    std::string value;
    if (flag->takes_value) {
      if (i + 1 >= argc || std::string(argv[i + 1]).rfind("--", 0) == 0) {
        throw std::invalid_argument(token + " needs a value");
      }
      value = argv[++i];
    }
    given_.emplace(token, value);
  }
}

std::string Args::value(const std::string& flag, const std::string& fallback) const {
  const Flag* f = find(flag);
  if (f == nullptr || !f->takes_value) {
    throw std::logic_error("Args::value: " + flag + " is not a flag with a value");
  }
  const auto it = given_.find(flag);
  return it == given_.end() ? fallback : it->second;
}

}  // namespace bimanual::cli
