// The console's door: a browser must present the credential before it sees telemetry or sends
// anything (the WebSocket upgrade carries it as /ws?token=...), and only one page controls the
// robot at a time. The credential is a random token made at each start (printed with the URL on
// the console's terminal) or a configured one (--credential-file, readable by its owner only).
// Init-time functions throw std::runtime_error naming the file and the fault.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace bimanual::console {

// 32 hex digits (128 bits) from the kernel's random source (getrandom).
std::string newToken();

// The first line of `path`: at least 16 characters of [A-Za-z0-9._~-] (so it fits a URL as is);
// the file must not be readable by group or others.
std::string readCredentialFile(const std::string& path);

// The value of `token` in a request target such as "/ws?token=abc&x=1" (none when absent).
std::optional<std::string> tokenOf(std::string_view target);

// Compares in time that depends on the lengths only, not on where the first difference is.
bool sameCredential(std::string_view given, std::string_view expected) noexcept;

}  // namespace bimanual::console
