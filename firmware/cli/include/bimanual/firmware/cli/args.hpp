// The command line of every executable, split one way before its values are read (values.hpp):
// each flag is one the tool declares, given at most once, and one that takes a value has it. A
// mistake throws std::invalid_argument whose what() names the flag and why ("--fast is given
// twice", "--summary needs a value", "unknown option '--speed'"); the tool prints it with its
// usage text and exits 2 (docs/architecture.md, "Errors").
#pragma once

#include <map>
#include <string>
#include <vector>

namespace bimanual::cli {

struct Flag {
  const char* name;  // "--duration" (or a short alias such as "-q")
  bool takes_value;
};

// A token is a flag when it starts with '-' and is not a number ("-0.5", "-inf" are arguments, so
// that a negative value or coordinate needs no quoting), and not "-" (stdin, by convention).
class Args {
 public:
  // Throws std::invalid_argument naming the flag: unknown, given twice, missing its value (at the
  // end, or followed by a "--" flag: no value of ours starts with "--"), or a bare argument when
  // the tool takes none. "-h"/"--help" anywhere only sets help(): nothing else is checked then.
  Args(int argc, const char* const* argv, std::vector<Flag> flags, bool takes_positional = false);

  bool help() const { return help_; }
  bool has(const std::string& flag) const { return given_.count(flag) != 0; }
  // The flag's value, or `fallback` when it is not given. Throws std::logic_error for a flag the
  // tool did not declare as taking a value (a programming error, not the user's).
  std::string value(const std::string& flag, const std::string& fallback = "") const;
  // The bare arguments, in order.
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  const Flag* find(const std::string& name) const;
  void parse(int argc, const char* const* argv, bool takes_positional);

  std::vector<Flag> flags_;
  std::map<std::string, std::string> given_;
  std::vector<std::string> positional_;
  bool help_ = false;
};

// `flags` followed by `more`: a tool's own flags and a shared set (telemetry's kDdsFlags).
template <class Range>
std::vector<Flag> withFlags(std::vector<Flag> flags, const Range& more) {
  flags.insert(flags.end(), std::begin(more), std::end(more));
  return flags;
}

}  // namespace bimanual::cli
