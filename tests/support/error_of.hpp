// The tests' one helper for init-time errors (docs/architecture.md, "Errors"): the message of the
// std::runtime_error a call throws, to check what it names.
#pragma once

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace bimanual::test {

// what() of the std::runtime_error (or subclass) that f() throws; a test failure and "" when it
// throws none.
template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a std::runtime_error";
  return "";
}

}  // namespace bimanual::test
