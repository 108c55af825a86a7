// Errors as values for the HAL: a code plus a short static reason. No allocation, no exceptions,
// trivially copyable, so a real-time loop can return and inspect it every cycle.
#pragma once

#include <cstdint>

namespace bimanual::hal {

enum class StatusCode : std::uint8_t {
  kOk = 0,
  kInvalidArgument,  // a command or parameter is NaN/Inf, out of range or malformed
  kInvalidState,     // call not allowed in the current lifecycle state (e.g. write before start)
  kNotReady,         // no fresh data yet (first cycle, device still booting)
  kStale,            // the newest state is older than the backend's staleness bound
  kMissedCycle,      // the backend could not keep up: a cycle was lost (see missed_cycles)
  kCommunication,    // transport error (socket, checksum, sequence, bus-off)
  kLimitViolation,   // a safety limit was breached by the device (not a saturated command)
  kFault,            // latched device/backend fault; only reset() clears it
  kUnsupported,      // the backend does not implement this operation
  kInternal,         // a bug or an unexpected library failure
};

// Short name of a code, for logs ("ok", "invalid_argument", ...). Static strings only.
constexpr const char* toString(StatusCode code) noexcept {
  switch (code) {
    case StatusCode::kOk:
      return "ok";
    case StatusCode::kInvalidArgument:
      return "invalid_argument";
    case StatusCode::kInvalidState:
      return "invalid_state";
    case StatusCode::kNotReady:
      return "not_ready";
    case StatusCode::kStale:
      return "stale";
    case StatusCode::kMissedCycle:
      return "missed_cycle";
    case StatusCode::kCommunication:
      return "communication";
    case StatusCode::kLimitViolation:
      return "limit_violation";
    case StatusCode::kFault:
      return "fault";
    case StatusCode::kUnsupported:
      return "unsupported";
    case StatusCode::kInternal:
      return "internal";
  }
  return "unknown";
}

// A status: code + reason. The reason MUST point to storage with static duration (a string
// literal): Status never owns or copies text, so it is safe to create and pass in real-time code.
class [[nodiscard]] Status {
 public:
  constexpr Status() noexcept = default;
  constexpr Status(StatusCode code, const char* reason) noexcept
      : code_(code), reason_(reason != nullptr ? reason : "") {}

  static constexpr Status Ok() noexcept { return Status{}; }

  constexpr bool ok() const noexcept { return code_ == StatusCode::kOk; }
  constexpr explicit operator bool() const noexcept { return ok(); }
  constexpr StatusCode code() const noexcept { return code_; }
  // Static text naming what went wrong; "" when ok.
  constexpr const char* reason() const noexcept { return reason_; }

 private:
  StatusCode code_ = StatusCode::kOk;
  const char* reason_ = "";
};

}  // namespace bimanual::hal
