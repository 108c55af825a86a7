// Command-line values, checked one way for every executable (bimanual_fw and the host tools): the
// whole token must be the value, and a bad one throws std::invalid_argument whose what() names the
// flag and the token, e.g. "--duration: '-1' must be in [0, 86400]". The caller prints it with
// its usage text (docs/architecture.md, "Errors": a bad argument is a usage error).
#pragma once

#include <string>
#include <vector>

namespace bimanual::cli {

// A finite number ("1.5", "-2e-3"; not "1.5s", "", "nan", "inf").
double number(const std::string& flag, const std::string& text);

// A finite number in [lo, hi].
double numberIn(const std::string& flag, const std::string& text, double lo, double hi);

// A whole number in [lo, hi] ("12"; not "12.5", "1e3x").
long long integer(const std::string& flag, const std::string& text, long long lo, long long hi);

// Any number, NaN and infinities included: for tools that must be able to send values the
// receiver's own validation has to reject (bimanual_teleop).
double anyNumber(const std::string& flag, const std::string& text);

// Finite numbers separated by spaces or commas ("0 0.1,-0.2"); empty text gives none.
std::vector<double> numberList(const std::string& flag, const std::string& text);

}  // namespace bimanual::cli
