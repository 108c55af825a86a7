// Every fault cause leads to the damped hold within 3 cycles and stays latched until an explicit
// reset. The loop runs the real controller (models from the shipped URDF) against scripted fake
// devices whose failures the test injects.
#include <gtest/gtest.h>

#include <limits>

#include "bimanual/control/urdf/urdf_loader.hpp"
#include "bimanual/firmware/loop/control_loop.hpp"
#include "error_of.hpp"
#include "panda.hpp"
#include "test_paths.hpp"

namespace bimanual::firmware {
namespace {

// A device that reports a fixed, valid state, with failures switched on by the test.
class FakeArm final : public hal::ArmInterface {
 public:
  explicit FakeArm(const hal::JointVector& q) {
    state_.q = q;
    state_.dq.setConstant(0.1);
  }
  hal::Status open() override { return {}; }
  hal::Status configure() override { return {}; }
  hal::Status start() override { return {}; }
  hal::Status stop() override { return {}; }
  hal::Status read(hal::ArmState& s) noexcept override {
    if (!stale) ++state_.sequence;
    s = state_;
    if (nan) s.q(2) = std::numeric_limits<double>::quiet_NaN();
    if (beyond_limit) s.q(3) = limits_.q_max(3) + 0.1;
    if (device_fault) return {hal::StatusCode::kFault, "injected device fault"};
    return {};
  }
  hal::Status write(const hal::ArmCommand& c) noexcept override {
    last = c;
    ++writes;
    return {};
  }
  hal::Status reset() noexcept override { return {}; }
  hal::Lifecycle lifecycle() const noexcept override { return hal::Lifecycle::kRunning; }
  bool compensatesGravity() const noexcept override { return true; }
  const hal::ArmLimits& limits() const noexcept override { return limits_; }
  const char* name() const noexcept override { return "fake"; }

  bool stale = false, nan = false, beyond_limit = false, device_fault = false;
  hal::ArmCommand last;
  int writes = 0;

 private:
  hal::ArmState state_;
  hal::ArmLimits limits_ = hal::pandaLimits();
};

hal::JointVector ready() {
  hal::JointVector q;
  q << 0.0, -0.785398, 0.0, -2.356194, 0.0, 1.570796, 0.785398;
  return q;
}

class FaultTest : public ::testing::Test {
 protected:
  explicit FaultTest(const pipeline::ControllerConfig& config = pipeline::ControllerConfig{},
                     bool healthy = true)
      : left_(test::loadPanda(model::BimanualLayout{}.X_W_base_left)),
        right_(test::loadPanda(model::BimanualLayout{}.X_W_base_right)),
        arm_l_(ready()),
        arm_r_(ready()),
        controller_(left_, right_, config, "panda_pad_contact"),
        loop_(LoopDevices{{&arm_l_, &arm_r_}, {nullptr, nullptr}}, controller_, SafetyConfig{},
              1e-3) {
    EXPECT_NO_THROW(loop_.boot());
    for (int i = 0; i < warmup_cycles_; ++i) step();
    if (healthy) {
      EXPECT_EQ(loop_.stateMachine().mode(), Mode::kIdle);
    }
  }

  void step(bool overrun = false) { loop_.cycle(0.001 * cycle_++, overrun); }

  // Cycles until the fault latches (at most `limit`); returns how many it took.
  int cyclesToFault(int limit = 10, bool overrun = false) {
    for (int n = 1; n <= limit; ++n) {
      step(overrun);
      if (loop_.stateMachine().faulted()) return n;
    }
    return limit + 1;
  }

  // The hold: no feed-forward in idle (no contact wrench, FCI-like gravity), so the command is the
  // joint damping against the measured 0.1 rad/s.
  void expectDampedHold(const FakeArm& arm) {
    for (int i = 0; i < 5; ++i) step();  // the hold is entered at the drives' torque rate
    const SafetyConfig safety;
    for (int j = 0; j < 7; ++j) {
      EXPECT_NEAR(arm.last.tau_d(j), -safety.hold_damping(j) * 0.1, 0.5) << "joint " << j;
    }
  }

  void expectLatchedThenReset(FakeArm& healed) {
    healed = FakeArm(ready());
    for (int i = 0; i < 100; ++i) step();
    EXPECT_TRUE(loop_.stateMachine().faulted()) << "a fault must stay latched";
    Command reset;
    reset.kind = static_cast<std::uint8_t>(CommandKind::kReset);
    loop_.request(Request::kReset);
    step();
    EXPECT_EQ(loop_.stateMachine().mode(), Mode::kIdle);
    for (int i = 0; i < 20; ++i) step();
    EXPECT_FALSE(loop_.stateMachine().faulted());
  }

  model::ArmModel left_, right_;
  FakeArm arm_l_, arm_r_;
  pipeline::BimanualController controller_;
  ControlLoop loop_;
  int cycle_ = 0;
  static constexpr int warmup_cycles_ = 50;
};

// SEIKO asked to keep every joint torque below 5 % of its limit, without the adaptive bounds that
// normally keep a state outside the limits feasible: the arms' own weight makes every QP
// infeasible, so SEIKO fails every cycle.
pipeline::ControllerConfig infeasibleSeiko() {
  pipeline::ControllerConfig c;
  c.seiko.torque_limit_ratio.setConstant(0.05);
  c.seiko.adaptive_torque_bounds = false;
  return c;
}

class SeikoFaultTest : public FaultTest {
 protected:
  SeikoFaultTest() : FaultTest(infeasibleSeiko(), /*healthy=*/false) {}
};

TEST_F(FaultTest, StaleStateHoldsWithinThreeCycles) {
  arm_r_.stale = true;
  EXPECT_LE(cyclesToFault(), 3);
  EXPECT_EQ(loop_.stateMachine().latchedFault(), FaultCode::kStaleArmState);
  expectDampedHold(arm_r_);
  expectLatchedThenReset(arm_r_);
}

TEST_F(FaultTest, NonFiniteStateHoldsAtOnce) {
  arm_l_.nan = true;
  EXPECT_LE(cyclesToFault(), 1);
  EXPECT_EQ(loop_.stateMachine().latchedFault(), FaultCode::kNonFinite);
  EXPECT_TRUE(arm_l_.last.tau_d.allFinite()) << "NaN must never reach a motor";
  expectDampedHold(arm_l_);
  expectLatchedThenReset(arm_l_);
}

TEST_F(FaultTest, JointLimitBreachHolds) {
  arm_l_.beyond_limit = true;
  EXPECT_LE(cyclesToFault(), 1);
  EXPECT_EQ(loop_.stateMachine().latchedFault(), FaultCode::kJointLimit);
  expectLatchedThenReset(arm_l_);
}

TEST_F(FaultTest, DeviceFaultHolds) {
  arm_r_.device_fault = true;
  EXPECT_LE(cyclesToFault(), 1);
  EXPECT_EQ(loop_.stateMachine().latchedFault(), FaultCode::kHalError);
  expectLatchedThenReset(arm_r_);
}

TEST_F(FaultTest, MissedDeadlinesHold) {
  const int n = cyclesToFault(SafetyConfig{}.overrun_cycles + 3, /*overrun=*/true);
  EXPECT_EQ(n, SafetyConfig{}.overrun_cycles);
  EXPECT_EQ(loop_.stateMachine().latchedFault(), FaultCode::kMissedDeadlines);
  expectDampedHold(arm_l_);
  expectLatchedThenReset(arm_l_);
}

TEST_F(SeikoFaultTest, RepeatedSeikoFailuresHold) {
  // The constructor's 50 warm-up cycles already ran into the failures.
  EXPECT_TRUE(loop_.stateMachine().faulted());
  EXPECT_EQ(loop_.stateMachine().latchedFault(), FaultCode::kSeikoFailure);
  const StateMachine& sm = loop_.stateMachine();
  const Event& fault = sm.event(sm.eventCount() - 1);
  EXPECT_EQ(fault.fault, FaultCode::kSeikoFailure);
  EXPECT_LE(fault.cycle, static_cast<std::uint64_t>(SafetyConfig{}.seiko_failure_cycles + 3))
      << "after the configured number of consecutive failures";
  expectDampedHold(arm_l_);
  for (int i = 0; i < 100; ++i) step();
  EXPECT_TRUE(loop_.stateMachine().faulted()) << "latched";
}

// A hand target the upstream validation would have rejected (NaN) reaches the controller anyway:
// the operator mapping refuses to anchor on it, and the loop holds, naming the refusal.
TEST_F(FaultTest, ARefusedUpdateHoldsNamingWhatWasRefused) {
  CommandRing ring(8);
  loop_.addCommandSource(&ring);
  loop_.request(Request::kTeleop);
  step();
  ASSERT_EQ(loop_.stateMachine().mode(), Mode::kTeleop);
  Command c;
  c.kind = static_cast<std::uint8_t>(CommandKind::kHandTarget);
  c.hand = 0;
  c.position_W = {std::numeric_limits<double>::quiet_NaN(), 0.2, 0.4};
  ASSERT_TRUE(ring.tryPush(c));
  EXPECT_LE(cyclesToFault(), 1);
  const StateMachine& sm = loop_.stateMachine();
  EXPECT_EQ(sm.latchedFault(), FaultCode::kRejectedUpdate);
  EXPECT_EQ(sm.event(sm.eventCount() - 1).fault_detail,
            static_cast<std::uint16_t>(pipeline::Status::kOperatorRejected));
  EXPECT_TRUE(arm_l_.last.tau_d.allFinite()) << "NaN must never reach a motor";
  expectDampedHold(arm_l_);
  expectLatchedThenReset(arm_l_);
}

TEST_F(FaultTest, BootThrowsNamingAnArmWithoutAValidState) {
  FakeArm broken(ready());
  broken.nan = true;
  ControlLoop loop(LoopDevices{{&arm_l_, &broken}, {nullptr, nullptr}}, controller_, SafetyConfig{},
                   1e-3);
  EXPECT_EQ(test::errorOf([&] { loop.boot(); }), "boot: first arm state is not finite");
}

TEST_F(FaultTest, OperatorRequestsCannotLeaveAFault) {
  arm_r_.nan = true;
  ASSERT_LE(cyclesToFault(), 1);
  arm_r_.nan = false;
  loop_.request(Request::kTeleop);
  step();
  EXPECT_TRUE(loop_.stateMachine().faulted());
}

}  // namespace
}  // namespace bimanual::firmware
