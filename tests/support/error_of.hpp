// The tests' one helper for errors thrown in words (docs/architecture.md, "Errors"): the message of
// the exception a call throws, to check what it names. E: std::runtime_error for init-time code,
// std::invalid_argument for command-line values.
#pragma once

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace bimanual::test {

// what() of the E (or subclass) that f() throws; a test failure and "" when it throws none.
template <class E = std::runtime_error, class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected the call to throw";
  return "";
}

}  // namespace bimanual::test
