// CommandValidator: every rejection reason, the rate limit, counters, and no allocation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "bimanual/firmware/alloc_probe/alloc_probe.hpp"
#include "bimanual/firmware/loop/commands.hpp"
#include "bimanual/firmware/loop/state_machine.hpp"

namespace bimanual::firmware {
namespace {

constexpr std::int64_t kSecond = 1000000000;

Command modeCommand(Mode mode) {
  Command c;
  c.kind = static_cast<std::uint8_t>(CommandKind::kModeSwitch);
  c.mode = static_cast<std::uint8_t>(mode);
  return c;
}

Command objectTarget(double x, double y, double z) {
  Command c;
  c.kind = static_cast<std::uint8_t>(CommandKind::kObjectTarget);
  c.position_W = {x, y, z};
  return c;
}

// A validator with a generous rate so that content tests are not rate limited.
CommandValidator contentValidator() {
  CommandLimits limits;
  limits.max_commands_per_second = 1000.0;
  limits.burst = 1000.0;
  return CommandValidator(limits);
}

TEST(CommandValidation, AcceptsEveryWellFormedKind) {
  CommandValidator v = contentValidator();
  EXPECT_EQ(v.validate(modeCommand(Mode::kIdle), 0), RejectReason::kNone);
  EXPECT_EQ(v.validate(modeCommand(Mode::kTeleop), 0), RejectReason::kNone);
  EXPECT_EQ(v.validate(modeCommand(Mode::kBimanual), 0), RejectReason::kNone);
  EXPECT_EQ(v.validate(modeCommand(Mode::kRelease), 0), RejectReason::kNone);
  Command reset;
  reset.kind = static_cast<std::uint8_t>(CommandKind::kReset);
  EXPECT_EQ(v.validate(reset, 0), RejectReason::kNone);
  EXPECT_EQ(v.validate(objectTarget(0.5, 0.0, 0.4), 0), RejectReason::kNone);
  Command hand = objectTarget(0.5, 0.2, 0.4);
  hand.kind = static_cast<std::uint8_t>(CommandKind::kHandTarget);
  hand.hand = 1;
  hand.orientation_W = {0.0, 1.0, 0.0, 0.0};
  EXPECT_EQ(v.validate(hand, 0), RejectReason::kNone);
  Command modes;
  modes.kind = static_cast<std::uint8_t>(CommandKind::kCommandModes);
  modes.hand = 0;
  modes.mode = kRotationTwist | kTranslationTwist;
  EXPECT_EQ(v.validate(modes, 0), RejectReason::kNone);
  EXPECT_EQ(v.counters().accepted, 8u);
  EXPECT_EQ(v.counters().rejected, 0u);
}

TEST(CommandValidation, RejectsUnknownKind) {
  CommandValidator v = contentValidator();
  Command c;
  c.kind = 0;
  EXPECT_EQ(v.validate(c, 0), RejectReason::kUnknownKind);
  c.kind = 99;
  EXPECT_EQ(v.validate(c, 0), RejectReason::kUnknownKind);
}

TEST(CommandValidation, RejectsNaNAndInfInAnyNumericField) {
  CommandValidator v = contentValidator();
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  for (double value : bad) {
    for (std::size_t i = 0; i < 3; ++i) {
      Command c = objectTarget(0.5, 0.0, 0.4);
      c.position_W[i] = value;
      EXPECT_EQ(v.validate(c, 0), RejectReason::kNonFinite) << "position " << i;
    }
    for (std::size_t i = 0; i < 4; ++i) {
      Command c = objectTarget(0.5, 0.0, 0.4);
      c.orientation_W[i] = value;
      EXPECT_EQ(v.validate(c, 0), RejectReason::kNonFinite) << "orientation " << i;
    }
    // Even a mode switch whose pose fields are unused must not carry garbage.
    Command m = modeCommand(Mode::kIdle);
    m.position_W[0] = value;
    EXPECT_EQ(v.validate(m, 0), RejectReason::kNonFinite);
  }
}

TEST(CommandValidation, RejectsUnknownModeId) {
  CommandValidator v = contentValidator();
  Command c = modeCommand(Mode::kIdle);
  c.mode = kModeCount;
  EXPECT_EQ(v.validate(c, 0), RejectReason::kUnknownMode);
  c.mode = 255;
  EXPECT_EQ(v.validate(c, 0), RejectReason::kUnknownMode);
}

TEST(CommandValidation, RejectsModesThatCannotBeRequested) {
  CommandValidator v = contentValidator();
  EXPECT_EQ(v.validate(modeCommand(Mode::kBoot), 0), RejectReason::kModeNotRequestable);
  EXPECT_EQ(v.validate(modeCommand(Mode::kFault), 0), RejectReason::kModeNotRequestable);
}

TEST(CommandValidation, RejectsUnknownHand) {
  CommandValidator v = contentValidator();
  Command c = objectTarget(0.5, 0.0, 0.4);
  c.kind = static_cast<std::uint8_t>(CommandKind::kHandTarget);
  c.hand = 2;
  EXPECT_EQ(v.validate(c, 0), RejectReason::kUnknownHand);
  c.kind = static_cast<std::uint8_t>(CommandKind::kCommandModes);
  EXPECT_EQ(v.validate(c, 0), RejectReason::kUnknownHand);
}

TEST(CommandValidation, RejectsCommandModesBeyondTheTwoBits) {
  CommandValidator v = contentValidator();
  Command c;
  c.kind = static_cast<std::uint8_t>(CommandKind::kCommandModes);
  c.mode = 4;
  EXPECT_EQ(v.validate(c, 0), RejectReason::kUnknownMode);
}

TEST(CommandValidation, RejectsPositionsOutsideTheWorkspaceOnEveryAxis) {
  CommandLimits limits;
  limits.workspace_min_W = {-1.0, -2.0, 0.0};
  limits.workspace_max_W = {1.0, 2.0, 1.5};
  limits.max_commands_per_second = 1000.0;
  limits.burst = 1000.0;
  CommandValidator v(limits);
  EXPECT_EQ(v.validate(objectTarget(1.0, 2.0, 1.5), 0), RejectReason::kNone);  // bounds inclusive
  EXPECT_EQ(v.validate(objectTarget(1.01, 0, 0.5), 0), RejectReason::kPositionOutOfRange);
  EXPECT_EQ(v.validate(objectTarget(-1.01, 0, 0.5), 0), RejectReason::kPositionOutOfRange);
  EXPECT_EQ(v.validate(objectTarget(0, 2.01, 0.5), 0), RejectReason::kPositionOutOfRange);
  EXPECT_EQ(v.validate(objectTarget(0, -2.01, 0.5), 0), RejectReason::kPositionOutOfRange);
  EXPECT_EQ(v.validate(objectTarget(0, 0, -0.01), 0), RejectReason::kPositionOutOfRange);
  EXPECT_EQ(v.validate(objectTarget(0, 0, 1.51), 0), RejectReason::kPositionOutOfRange);
}

TEST(CommandValidation, RejectsNonUnitQuaternion) {
  CommandValidator v = contentValidator();
  Command c = objectTarget(0.5, 0.0, 0.4);
  c.orientation_W = {0.0, 0.0, 0.0, 0.0};
  EXPECT_EQ(v.validate(c, 0), RejectReason::kOrientationNotUnit);
  c.orientation_W = {1.01, 0.0, 0.0, 0.0};
  EXPECT_EQ(v.validate(c, 0), RejectReason::kOrientationNotUnit);
  const double h = std::sqrt(0.5);
  c.orientation_W = {h, 0.0, h, 0.0};
  EXPECT_EQ(v.validate(c, 0), RejectReason::kNone);
}

TEST(CommandValidation, RateLimitAllowsBurstThenSustainedRate) {
  CommandLimits limits;
  limits.max_commands_per_second = 10.0;  // one per 100 ms
  limits.burst = 3.0;
  CommandValidator v(limits);
  const Command c = modeCommand(Mode::kIdle);
  const std::int64_t t0 = 5 * kSecond;
  for (int i = 0; i < 3; ++i) EXPECT_EQ(v.validate(c, t0), RejectReason::kNone) << i;
  EXPECT_EQ(v.validate(c, t0), RejectReason::kRateLimited);
  EXPECT_EQ(v.validate(c, t0 + kSecond / 20), RejectReason::kRateLimited);  // 50 ms: not yet
  EXPECT_EQ(v.validate(c, t0 + kSecond / 10), RejectReason::kNone);         // 100 ms: one token
  EXPECT_EQ(v.validate(c, t0 + kSecond / 10), RejectReason::kRateLimited);
  // After a long pause the budget refills only up to the burst.
  const std::int64_t t1 = t0 + 60 * kSecond;
  for (int i = 0; i < 3; ++i) EXPECT_EQ(v.validate(c, t1), RejectReason::kNone) << i;
  EXPECT_EQ(v.validate(c, t1), RejectReason::kRateLimited);
  // 100 commands within one second at 10/s + burst 3: at most 13 accepted.
  CommandValidator w(limits);
  int accepted = 0;
  for (int i = 0; i < 100; ++i) {
    if (w.validate(c, t0 + i * (kSecond / 100)) == RejectReason::kNone) ++accepted;
  }
  EXPECT_LE(accepted, 13);
  EXPECT_GE(accepted, 12);
}

TEST(CommandValidation, InvalidCommandsDoNotConsumeRateBudget) {
  CommandLimits limits;
  limits.max_commands_per_second = 1.0;
  limits.burst = 1.0;
  CommandValidator v(limits);
  Command bad = modeCommand(Mode::kIdle);
  bad.mode = 200;
  for (int i = 0; i < 10; ++i) EXPECT_EQ(v.validate(bad, 0), RejectReason::kUnknownMode);
  EXPECT_EQ(v.validate(modeCommand(Mode::kIdle), 0), RejectReason::kNone);
}

TEST(CommandValidation, CountsEveryRejectionByReason) {
  CommandLimits limits;
  limits.max_commands_per_second = 1.0;
  limits.burst = 1.0;
  CommandValidator v(limits);
  Command unknown;
  unknown.kind = 42;
  v.validate(unknown, 0);
  v.validate(unknown, 0);
  v.validate(modeCommand(Mode::kFault), 0);
  v.validate(modeCommand(Mode::kIdle), 0);  // accepted
  v.validate(modeCommand(Mode::kIdle), 0);  // rate limited
  v.demoteAccepted(RejectReason::kQueueFull);
  const CommandCounters& n = v.counters();
  EXPECT_EQ(n.accepted, 0u);
  EXPECT_EQ(n.rejected, 5u);
  EXPECT_EQ(n.rejected_by_reason[static_cast<std::size_t>(RejectReason::kUnknownKind)], 2u);
  EXPECT_EQ(n.rejected_by_reason[static_cast<std::size_t>(RejectReason::kModeNotRequestable)], 1u);
  EXPECT_EQ(n.rejected_by_reason[static_cast<std::size_t>(RejectReason::kRateLimited)], 1u);
  EXPECT_EQ(n.rejected_by_reason[static_cast<std::size_t>(RejectReason::kQueueFull)], 1u);
}

TEST(CommandValidation, EveryReasonHasADistinctText) {
  for (std::size_t i = 0; i < kRejectReasonCount; ++i) {
    const std::string text = rejectReasonText(static_cast<RejectReason>(i));
    EXPECT_FALSE(text.empty());
    EXPECT_NE(text, "unknown reason") << i;
    for (std::size_t j = 0; j < i; ++j) {
      EXPECT_NE(text, rejectReasonText(static_cast<RejectReason>(j)));
    }
  }
}

TEST(CommandValidation, RejectsInconsistentLimitsAtConstruction) {
  CommandLimits limits;
  limits.max_commands_per_second = 0.0;
  EXPECT_THROW(CommandValidator{limits}, std::runtime_error);
  limits = CommandLimits{};
  limits.workspace_min_W[2] = limits.workspace_max_W[2];
  EXPECT_THROW(CommandValidator{limits}, std::runtime_error);
}

TEST(CommandValidation, MapsAcceptedCommandsToStateMachineRequests) {
  EXPECT_EQ(toRequest(modeCommand(Mode::kIdle)), Request::kIdle);
  EXPECT_EQ(toRequest(modeCommand(Mode::kTeleop)), Request::kTeleop);
  EXPECT_EQ(toRequest(modeCommand(Mode::kBimanual)), Request::kBimanual);
  EXPECT_EQ(toRequest(modeCommand(Mode::kRelease)), Request::kRelease);
  Command reset;
  reset.kind = static_cast<std::uint8_t>(CommandKind::kReset);
  EXPECT_EQ(toRequest(reset), Request::kReset);
  EXPECT_FALSE(toRequest(objectTarget(0, 0, 0.5)).has_value());
}

TEST(CommandValidation, ValidationAllocatesNothing) {
  CommandValidator v = contentValidator();
  Command nan = objectTarget(std::nan(""), 0, 0);
  bimanual::rt::AllocationScope scope;
  for (int i = 0; i < 100; ++i) {
    v.validate(objectTarget(0.5, 0.0, 0.4), i);
    v.validate(nan, i);
  }
  EXPECT_EQ(scope.count(), 0u);
}

}  // namespace
}  // namespace bimanual::firmware
