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

// A duration in seconds: finite, > 0 and <= max_s ("'-1' must be > 0 s", "'1e6' must be <= 86400
// s").
double duration(const std::string& flag, const std::string& text, double max_s);

// A whole number in [lo, hi] ("12"; not "12.5", "1e3x").
long long integer(const std::string& flag, const std::string& text, long long lo, long long hi);

// A whole number in [lo, hi], decimal or 0x hexadecimal ("273", "0x111"): CAN identifiers.
long long integerOrHex(const std::string& flag, const std::string& text, long long lo,
                       long long hi);

// Any number, NaN and infinities included: for tools that must be able to send values the
// receiver's own validation has to reject (bimanual_teleop).
double anyNumber(const std::string& flag, const std::string& text);

// Finite numbers separated by spaces or commas ("0 0.1,-0.2"); empty text gives none.
std::vector<double> numberList(const std::string& flag, const std::string& text);

// As numberList, each number in [lo, hi].
std::vector<double> numberListIn(const std::string& flag, const std::string& text, double lo,
                                 double hi);

}  // namespace bimanual::cli
