// The lifecycle every HAL device follows, and a small helper that backends use to enforce it.
//
//   kClosed --open()--> kOpened --configure()--> kConfigured --start()--> kRunning
//                                  ^                                  |       |
//                                  +-------------- stop() ------------+       | fault detected
//                                                                             v
//                                 kRunning <------ reset() (explicit) ------ kFault (latched)
//
// open/configure/start/stop run OUTSIDE the real-time loop and may allocate, block or do I/O.
// read/write/reset are real-time safe: no allocation, no locks, no blocking I/O, no exceptions.
// stop() from kFault is allowed (goes to kConfigured). Calling anything out of order returns
// StatusCode::kInvalidState and changes nothing.
#pragma once

#include <cstdint>

#include "bimanual/hal/status.hpp"

namespace bimanual::hal {

enum class Lifecycle : std::uint8_t { kClosed, kOpened, kConfigured, kRunning, kFault };

constexpr const char* toString(Lifecycle s) noexcept {
  switch (s) {
    case Lifecycle::kClosed:
      return "closed";
    case Lifecycle::kOpened:
      return "opened";
    case Lifecycle::kConfigured:
      return "configured";
    case Lifecycle::kRunning:
      return "running";
    case Lifecycle::kFault:
      return "fault";
  }
  return "unknown";
}

// Transition bookkeeping shared by backends (not required, but keeps them consistent).
class LifecycleTracker {
 public:
  constexpr Lifecycle state() const noexcept { return state_; }
  constexpr bool running() const noexcept { return state_ == Lifecycle::kRunning; }

  constexpr Status open() noexcept { return move(Lifecycle::kClosed, Lifecycle::kOpened, "open"); }
  constexpr Status configure() noexcept {
    if (state_ == Lifecycle::kConfigured) return Status::Ok();  // re-configure is allowed
    return move(Lifecycle::kOpened, Lifecycle::kConfigured, "configure");
  }
  constexpr Status start() noexcept {
    return move(Lifecycle::kConfigured, Lifecycle::kRunning, "start");
  }
  constexpr Status stop() noexcept {
    if (state_ == Lifecycle::kRunning || state_ == Lifecycle::kFault) {
      state_ = Lifecycle::kConfigured;
      return Status::Ok();
    }
    return Status{StatusCode::kInvalidState, "stop: device is not running"};
  }
  // Latches a fault (only from kRunning; a fault before start is reported by the failing call).
  constexpr void fault() noexcept {
    if (state_ == Lifecycle::kRunning) state_ = Lifecycle::kFault;
  }
  constexpr Status reset() noexcept {
    if (state_ == Lifecycle::kFault) state_ = Lifecycle::kRunning;
    if (state_ == Lifecycle::kRunning) return Status::Ok();
    return Status{StatusCode::kInvalidState, "reset: device is not running"};
  }
  // Status to return from read/write when not kRunning.
  constexpr Status requireRunning() const noexcept {
    if (state_ == Lifecycle::kRunning) return Status::Ok();
    if (state_ == Lifecycle::kFault) return Status{StatusCode::kFault, "device fault latched"};
    return Status{StatusCode::kInvalidState, "device not started"};
  }

 private:
  constexpr Status move(Lifecycle from, Lifecycle to, const char* /*what*/) noexcept {
    if (state_ != from) return Status{StatusCode::kInvalidState, "lifecycle call out of order"};
    state_ = to;
    return Status::Ok();
  }
  Lifecycle state_ = Lifecycle::kClosed;
};

}  // namespace bimanual::hal
