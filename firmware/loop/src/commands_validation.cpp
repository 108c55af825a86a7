#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "bimanual/firmware/loop/commands.hpp"
#include "bimanual/firmware/loop/state_machine.hpp"

namespace bimanual::firmware {

const char* rejectReasonText(RejectReason reason) noexcept {
  switch (reason) {
    case RejectReason::kNone:
      return "accepted";
    case RejectReason::kUnknownKind:
      return "unknown command kind";
    case RejectReason::kNonFinite:
      return "NaN or Inf in position/orientation";
    case RejectReason::kUnknownMode:
      return "unknown mode id";
    case RejectReason::kModeNotRequestable:
      return "mode cannot be requested (boot/fault)";
    case RejectReason::kUnknownHand:
      return "unknown hand id (0 left, 1 right)";
    case RejectReason::kPositionOutOfRange:
      return "target position outside workspace";
    case RejectReason::kOrientationNotUnit:
      return "orientation quaternion not unit norm";
    case RejectReason::kRateLimited:
      return "command rate limit exceeded";
    case RejectReason::kQueueFull:
      return "command queue to the loop full";
  }
  return "unknown reason";
}

std::optional<Request> toRequest(const Command& c) noexcept {
  if (c.kind == static_cast<std::uint8_t>(CommandKind::kReset)) return Request::kReset;
  if (c.kind != static_cast<std::uint8_t>(CommandKind::kModeSwitch)) return std::nullopt;
  switch (static_cast<Mode>(c.mode)) {
    case Mode::kIdle:
      return Request::kIdle;
    case Mode::kTeleop:
      return Request::kTeleop;
    case Mode::kBimanual:
      return Request::kBimanual;
    case Mode::kRelease:
      return Request::kRelease;
    default:
      return std::nullopt;
  }
}

namespace {
constexpr std::int64_t kNsPerSecond = 1000000000;

bool allFinite(const Command& c) {
  const auto finite = [](double v) { return std::isfinite(v); };
  return std::all_of(c.position_W.begin(), c.position_W.end(), finite) &&
         std::all_of(c.orientation_W.begin(), c.orientation_W.end(), finite);
}

RejectReason checkPose(const Command& c, const CommandLimits& limits) {
  for (std::size_t i = 0; i < 3; ++i) {
    if (c.position_W[i] < limits.workspace_min_W[i] ||
        c.position_W[i] > limits.workspace_max_W[i]) {
      return RejectReason::kPositionOutOfRange;
    }
  }
  double norm2 = 0.0;
  for (double v : c.orientation_W) norm2 += v * v;
  if (std::abs(std::sqrt(norm2) - 1.0) > limits.quaternion_norm_tolerance) {
    return RejectReason::kOrientationNotUnit;
  }
  return RejectReason::kNone;
}

RejectReason checkMode(std::uint8_t mode_id) {
  if (mode_id >= kModeCount) return RejectReason::kUnknownMode;
  const auto mode = static_cast<Mode>(mode_id);
  if (mode == Mode::kBoot || mode == Mode::kFault) return RejectReason::kModeNotRequestable;
  return RejectReason::kNone;
}
}  // namespace

RateLimiter::RateLimiter(double per_second, double burst) {
  if (!(per_second > 0.0) || !(burst >= 1.0)) {
    throw std::runtime_error("rate limit: the rate must be > 0 per second and the burst >= 1");
  }
  cost_ns_ = static_cast<std::int64_t>(static_cast<double>(kNsPerSecond) / per_second);
  budget_cap_ns_ = static_cast<std::int64_t>(burst * static_cast<double>(cost_ns_));
  budget_ns_ = budget_cap_ns_;
}

bool RateLimiter::take(std::int64_t now_ns) noexcept {
  if (have_last_ && now_ns > last_ns_) {
    budget_ns_ = std::min(budget_cap_ns_, budget_ns_ + (now_ns - last_ns_));
  }
  if (!have_last_ || now_ns > last_ns_) last_ns_ = now_ns;
  have_last_ = true;
  if (budget_ns_ < cost_ns_) return false;
  budget_ns_ -= cost_ns_;
  return true;
}

CommandValidator::CommandValidator(const CommandLimits& limits)
    : limits_(limits), rate_(limits.max_commands_per_second, limits.burst) {
  for (std::size_t i = 0; i < 3; ++i) {
    if (!(limits.workspace_min_W[i] < limits.workspace_max_W[i])) {
      throw std::runtime_error("CommandLimits: workspace_min_W must be below workspace_max_W");
    }
  }
}

RejectReason CommandValidator::checkContent(const Command& c) const noexcept {
  // NaN/Inf first: every numeric field must be finite whatever the kind, so a sender bug that
  // leaves garbage in "unused" fields is caught rather than silently ignored.
  if (!allFinite(c)) return RejectReason::kNonFinite;
  switch (static_cast<CommandKind>(c.kind)) {
    case CommandKind::kModeSwitch:
      return checkMode(c.mode);
    case CommandKind::kReset:
      return RejectReason::kNone;
    case CommandKind::kObjectTarget:
      return checkPose(c, limits_);
    case CommandKind::kHandTarget:
      if (c.hand > static_cast<std::uint8_t>(Hand::kRight)) return RejectReason::kUnknownHand;
      return checkPose(c, limits_);
    case CommandKind::kCommandModes:
      if (c.hand > static_cast<std::uint8_t>(Hand::kRight)) return RejectReason::kUnknownHand;
      if (c.mode > (kRotationTwist | kTranslationTwist)) return RejectReason::kUnknownMode;
      return RejectReason::kNone;
  }
  return RejectReason::kUnknownKind;
}

RejectReason CommandValidator::validate(const Command& command, std::int64_t now_ns) noexcept {
  RejectReason reason = checkContent(command);
  if (reason == RejectReason::kNone && !rate_.take(now_ns)) reason = RejectReason::kRateLimited;
  if (reason == RejectReason::kNone) {
    ++counters_.accepted;
  } else {
    countRejection(reason);
  }
  return reason;
}

void CommandValidator::demoteAccepted(RejectReason reason) noexcept {
  if (counters_.accepted > 0) --counters_.accepted;
  countRejection(reason);
}

void CommandValidator::countRejection(RejectReason reason) noexcept {
  ++counters_.rejected;
  const auto index = static_cast<std::size_t>(reason);
  if (index < kRejectReasonCount) ++counters_.rejected_by_reason[index];
}

}  // namespace bimanual::firmware
