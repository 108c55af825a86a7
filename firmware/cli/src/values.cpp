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

long long integerIn(const std::string& flag, const std::string& text, const char* digits, int base,
                    long long lo, long long hi) {
  if (digits[0] == '\0' || std::isspace(static_cast<unsigned char>(digits[0]))) {
    bad(flag, text, "is not a whole number");
  }
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(digits, &end, base);
  if (end == digits || *end != '\0') bad(flag, text, "is not a whole number");
  if (errno == ERANGE || v < lo || v > hi) {
    bad(flag, text,
        "must be a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return v;
}

// The tokens of a list: separated by spaces or commas.
std::vector<std::string> listTokens(const std::string& text) {
  std::string spaced = text;
  for (char& c : spaced) {
    if (c == ',') c = ' ';
  }
  std::istringstream in(spaced);
  std::vector<std::string> tokens;
  for (std::string token; in >> token;) tokens.push_back(token);
  return tokens;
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

double duration(const std::string& flag, const std::string& text, double max_s) {
  const double v = number(flag, text);
  if (!(v > 0.0)) bad(flag, text, "must be > 0 s");
  if (v > max_s) bad(flag, text, "must be <= " + show(max_s) + " s");
  return v;
}

long long integer(const std::string& flag, const std::string& text, long long lo, long long hi) {
  return integerIn(flag, text, text.c_str(), 10, lo, hi);
}

long long integerOrHex(const std::string& flag, const std::string& text, long long lo,
                       long long hi) {
  const bool hex = text.rfind("0x", 0) == 0 || text.rfind("0X", 0) == 0;
  // A sign after the prefix ("0x-1") is not a hexadecimal number; strtoll would take it.
  if (hex && text.size() > 2 && (text[2] == '-' || text[2] == '+')) {
    bad(flag, text, "is not a whole number");
  }
  return hex ? integerIn(flag, text, text.c_str() + 2, 16, lo, hi) : integer(flag, text, lo, hi);
}

std::vector<double> numberList(const std::string& flag, const std::string& text) {
  std::vector<double> values;
  for (const std::string& token : listTokens(text)) values.push_back(number(flag, token));
  return values;
}

std::vector<double> numberListIn(const std::string& flag, const std::string& text, double lo,
                                 double hi) {
  std::vector<double> values;
  for (const std::string& token : listTokens(text)) values.push_back(numberIn(flag, token, lo, hi));
  return values;
}

}  // namespace bimanual::cli
