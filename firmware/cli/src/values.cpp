#include "bimanual/firmware/cli/values.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace bimanual::cli {
namespace {

[[noreturn]] void bad(const std::string& flag, const std::string& text, const std::string& why) {
  throw std::invalid_argument(flag + ": '" + text + "' " + why);
}

std::string show(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

double anyNumber(const std::string& flag, const std::string& text) {
  // strtod skips leading white space; a value is only ever the whole token.
  if (text.empty() || std::isspace(static_cast<unsigned char>(text.front()))) {
    bad(flag, text, "is not a number");
  }
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0') bad(flag, text, "is not a number");
  if (errno == ERANGE && std::isfinite(v)) bad(flag, text, "is too close to zero");
  return v;
}

double number(const std::string& flag, const std::string& text) {
  const double v = anyNumber(flag, text);
  if (!std::isfinite(v)) bad(flag, text, "is not finite");
  return v;
}

double numberIn(const std::string& flag, const std::string& text, double lo, double hi) {
  const double v = number(flag, text);
  if (v < lo || v > hi) bad(flag, text, "must be in [" + show(lo) + ", " + show(hi) + "]");
  return v;
}

long long integer(const std::string& flag, const std::string& text, long long lo, long long hi) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text.front()))) {
    bad(flag, text, "is not a whole number");
  }
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (end == text.c_str() || *end != '\0') bad(flag, text, "is not a whole number");
  if (errno == ERANGE || v < lo || v > hi) {
    bad(flag, text,
        "must be a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return v;
}

std::vector<double> numberList(const std::string& flag, const std::string& text) {
  std::string spaced = text;
  for (char& c : spaced) {
    if (c == ',') c = ' ';
  }
  std::istringstream in(spaced);
  std::vector<double> values;
  for (std::string token; in >> token;) values.push_back(number(flag, token));
  return values;
}

}  // namespace bimanual::cli
