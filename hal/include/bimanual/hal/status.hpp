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

// A status: code + reason, the one shape of every real-time status whose failures carry a reason
// (hal::Status, seiko::Status; docs/architecture.md, "Errors"). Code: an enum class with kOk. The
// reason MUST point to storage with static duration (a string literal): a status never owns or
// copies text, so it is safe to create and pass in real-time code.
template <class Code>
class [[nodiscard]] BasicStatus {
 public:
  constexpr BasicStatus() noexcept = default;
  constexpr BasicStatus(Code code, const char* reason) noexcept
      : code_(code), reason_(reason != nullptr ? reason : "") {}

  static constexpr BasicStatus Ok() noexcept { return BasicStatus{}; }

  constexpr bool ok() const noexcept { return code_ == Code::kOk; }
  constexpr explicit operator bool() const noexcept { return ok(); }
  constexpr Code code() const noexcept { return code_; }
  // Static text naming what went wrong; "" when ok.
  constexpr const char* reason() const noexcept { return reason_; }

 private:
  Code code_ = Code::kOk;
  const char* reason_ = "";
};

using Status = BasicStatus<StatusCode>;

}  // namespace bimanual::hal
