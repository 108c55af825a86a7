// Operator commands and their validation, independent of DDS.
//
// Every command that reaches the controller passes CommandValidator first: a command with a
// non-finite number, an unknown kind/mode/hand, a target outside the workspace, a non-unit
// quaternion, or one beyond the rate limit is rejected with a reason and counted. Only accepted
// commands are handed to the real-time thread, so bad input never reaches the loop.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <type_traits>

#include "bimanual/firmware/loop/telemetry_types.hpp"

namespace bimanual::firmware {

enum class CommandKind : std::uint8_t {
  kModeSwitch = 1,
  kReset = 2,
  kObjectTarget = 3,  // pose of the object in W
  kHandTarget = 4,    // pose of one hand's contact frame in W
  kCommandModes =
      5,  // one device's pose/twist modes: `mode` bits kRotationTwist, kTranslationTwist
};

// Bits of Command::mode for kCommandModes (clear: pose mode for that part).
inline constexpr std::uint8_t kRotationTwist = 1u << 0, kTranslationTwist = 1u << 1;

enum class Hand : std::uint8_t { kLeft = 0, kRight = 1 };

// Plain form of bimanual_msgs::msg::dds_::Command_ (what the RT thread receives).
struct Command {
  std::uint32_t seq = 0;
  std::int64_t stamp_ns = 0;
  std::uint8_t kind = 0;  // raw ids: validation checks them before anyone casts
  std::uint8_t mode = 0;
  std::uint8_t hand = 0;
  std::array<double, 3> position_W{};
  std::array<double, 4> orientation_W{1.0, 0.0, 0.0, 0.0};  // w, x, y, z
};
static_assert(std::is_trivially_copyable_v<Command>);

enum class RejectReason : std::uint16_t {
  kNone = 0,
  kUnknownKind = 1,
  kNonFinite = 2,           // NaN or Inf in a position or orientation field
  kUnknownMode = 3,         // mode id is not a state-machine mode
  kModeNotRequestable = 4,  // boot and fault cannot be requested (reset leaves fault)
  kUnknownHand = 5,
  kPositionOutOfRange = 6,  // target outside the configured workspace box
  kOrientationNotUnit = 7,  // quaternion norm too far from 1
  kRateLimited = 8,         // more commands than the configured rate allows
  kQueueFull = 9,           // accepted but the ring to the RT thread was full
};
inline constexpr std::size_t kRejectReasonCount = 10;

// Short human-readable text naming what is wrong, e.g. "position outside workspace".
const char* rejectReasonText(RejectReason reason) noexcept;

enum class Request : std::uint8_t;  // state_machine.hpp
// The state-machine request an accepted mode-switch or reset command stands for (nullopt for
// targets, which the loop applies to its references instead).
std::optional<Request> toRequest(const Command& accepted) noexcept;

struct CommandLimits {
  std::array<double, 3> workspace_min_W{-1.5, -1.5, -0.5};  // [m]
  std::array<double, 3> workspace_max_W{1.5, 1.5, 2.0};
  double quaternion_norm_tolerance = 1e-3;
  double max_commands_per_second = 20.0;  // sustained rate
  double burst = 5.0;                     // commands allowed back to back
};

struct CommandCounters {
  std::uint64_t accepted = 0;
  std::uint64_t rejected = 0;
  std::array<std::uint64_t, kRejectReasonCount> rejected_by_reason{};
};

// A token bucket on the receiver's monotonic clock: `per_second` sustained, `burst` back to back.
// Allocation-free; one caller.
class RateLimiter {
 public:
  // Init-time: throws std::runtime_error unless per_second > 0 and burst >= 1.
  RateLimiter(double per_second, double burst);
  bool take(std::int64_t now_ns) noexcept;  // false: over the rate (nothing consumed)

 private:
  std::int64_t cost_ns_;        // budget one message costs
  std::int64_t budget_cap_ns_;  // burst * cost
  std::int64_t budget_ns_;
  std::int64_t last_ns_ = 0;
  bool have_last_ = false;
};

// Validates commands and keeps the rate-limit state and counters. Not thread-safe: one caller
// (the command thread). Allocation-free after construction.
class CommandValidator {
 public:
  // Init-time: throws std::runtime_error naming a limit that is out of range.
  explicit CommandValidator(const CommandLimits& limits = {});

  // Checks content, then the rate (a rejected command does not consume rate budget).
  // now_ns: the receiver's monotonic clock. Counts the verdict.
  RejectReason validate(const Command& command, std::int64_t now_ns) noexcept;
  // Checks content only (no rate, no counting), e.g. for a sender's local pre-check.
  RejectReason checkContent(const Command& command) const noexcept;
  // Moves a command that validate() accepted to the rejected counts, for a rejection decided
  // afterwards (kQueueFull: the ring to the RT thread was full).
  void demoteAccepted(RejectReason reason) noexcept;

  const CommandCounters& counters() const noexcept { return counters_; }
  const CommandLimits& limits() const noexcept { return limits_; }

 private:
  void countRejection(RejectReason reason) noexcept;

  CommandLimits limits_;
  RateLimiter rate_;
  CommandCounters counters_;
};

}  // namespace bimanual::firmware
