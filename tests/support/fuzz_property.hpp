// What the fuzz targets (tests/fuzz) assert, without GoogleTest: a violated property prints what
// was expected and the offending text, then aborts, so that libFuzzer keeps the input as a crash
// artifact (crash-<sha1>) to be added to the target's corpus as a regression input.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

namespace bimanual::test::fuzz {

[[noreturn]] inline void fail(const char* property, const std::string& detail = "") {
  std::fprintf(stderr, "fuzz property violated: %s\n%s%s", property, detail.c_str(),
               detail.empty() ? "" : "\n");
  std::abort();
}

inline void require(bool ok, const char* property, const std::string& detail = "") {
  if (!ok) fail(property, detail);
}

inline std::string text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// An error that says where: its message starts with `source` followed by ':' (the loaders'
// "file:line:col: key: what" and the scripts' "file:line N: what").
inline bool startsWithSource(const std::string& message, const std::string& source) {
  return message.size() > source.size() && message.compare(0, source.size(), source) == 0 &&
         message[source.size()] == ':';
}

// Runs `body` and hands a std::exception it throws to `on_error`, which checks the message; any
// other exception is a violated property (every door reports bad input as a std::exception).
template <typename Body, typename OnError>
void expectAcceptOrError(Body&& body, OnError&& on_error) {
  try {
    body();
  } catch (const std::exception& e) {
    on_error(e);
  } catch (...) {
    fail("an error is a std::exception with a message");
  }
}

}  // namespace bimanual::test::fuzz
