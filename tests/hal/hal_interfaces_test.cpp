// The HAL headers compile on their own, the value types are fixed-size and trivially copyable
// where they should be, and the helpers (Status, LifecycleTracker, saturate) do what
// they document without allocating; monotonicNs reads CLOCK_MONOTONIC.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <ctime>
#include <limits>
#include <type_traits>

#include "bimanual/firmware/alloc_probe/alloc_probe.hpp"
#include "bimanual/hal/hal.hpp"

namespace bimanual::hal {
namespace {

static_assert(std::is_trivially_copyable_v<Status>);
static_assert(sizeof(Status) <= 16);
static_assert(kArmJoints == 7);
static_assert(JointVector::RowsAtCompileTime == 7);

// A minimal backend: proves the interface is implementable and shows the intended lifecycle.
class FakeArm final : public ArmInterface {
 public:
  Status open() override { return life_.open(); }
  Status configure() override { return life_.configure(); }
  Status start() override { return life_.start(); }
  Status stop() override { return life_.stop(); }
  Status read(ArmState& s) noexcept override {
    if (Status st = life_.requireRunning(); !st) return st;
    s = state_;
    ++state_.sequence;
    return Status::Ok();
  }
  Status write(const ArmCommand& c) noexcept override {
    if (Status st = life_.requireRunning(); !st) return st;
    if (!c.tau_d.allFinite()) {
      life_.fault();
      return Status{StatusCode::kInvalidArgument, "tau_d not finite"};
    }
    applied_ = c.tau_d.cwiseMax(-limits_.tau_max).cwiseMin(limits_.tau_max);
    return Status::Ok();
  }
  Status reset() noexcept override { return life_.reset(); }
  Lifecycle lifecycle() const noexcept override { return life_.state(); }
  bool compensatesGravity() const noexcept override { return true; }
  const ArmLimits& limits() const noexcept override { return limits_; }
  const char* name() const noexcept override { return "fake"; }

  JointVector applied_ = JointVector::Zero();

 private:
  LifecycleTracker life_;
  ArmState state_;
  ArmLimits limits_ = pandaLimits();
};

TEST(HalStatus, OkAndErrorCarryStaticReasons) {
  Status ok = Status::Ok();
  EXPECT_TRUE(ok.ok());
  EXPECT_STREQ(ok.reason(), "");
  Status bad{StatusCode::kStale, "state older than 3 cycles"};
  EXPECT_FALSE(bad);
  EXPECT_EQ(bad.code(), StatusCode::kStale);
  EXPECT_STREQ(toString(bad.code()), "stale");
  EXPECT_STREQ(bad.reason(), "state older than 3 cycles");
}

// monotonicNs is CLOCK_MONOTONIC in ns: never goes back, follows the kernel's clock, allocates
// nothing (it is read every cycle).
TEST(HalClock, MonotonicNsFollowsClockMonotonic) {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  const std::int64_t before = static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
  std::int64_t last = monotonicNs();
  bool forward = true;
  {
    rt::AllocationScope scope;
    for (int i = 0; i < 1000; ++i) {
      const std::int64_t now = monotonicNs();
      forward = forward && now >= last;
      last = now;
    }
    EXPECT_EQ(scope.count(), 0u);
  }
  EXPECT_TRUE(forward);
  EXPECT_GE(last, before);
  EXPECT_LT(last - before, 1000000000);  // within a second of the kernel's reading
}

TEST(HalLifecycle, EnforcesOrderAndLatchesFaults) {
  FakeArm arm;
  ArmState s;
  EXPECT_EQ(arm.read(s).code(), StatusCode::kInvalidState);
  EXPECT_EQ(arm.start().code(), StatusCode::kInvalidState);  // not configured
  ASSERT_TRUE(arm.open());
  ASSERT_TRUE(arm.configure());
  ASSERT_TRUE(arm.start());
  EXPECT_EQ(arm.lifecycle(), Lifecycle::kRunning);

  ArmCommand cmd;
  cmd.tau_d(0) = std::numeric_limits<double>::quiet_NaN();
  {
    rt::AllocationScope scope;
    EXPECT_TRUE(arm.read(s));
    EXPECT_EQ(arm.write(cmd).code(), StatusCode::kInvalidArgument);
    EXPECT_EQ(arm.read(s).code(), StatusCode::kFault);  // latched
    EXPECT_TRUE(arm.reset());
    EXPECT_TRUE(arm.read(s));
    cmd.tau_d.setConstant(100.0);
    EXPECT_TRUE(arm.write(cmd));
    EXPECT_EQ(scope.count(), 0u);
  }
  EXPECT_DOUBLE_EQ(arm.applied_(0), 87.0);
  EXPECT_DOUBLE_EQ(arm.applied_(6), 12.0);
  EXPECT_TRUE(arm.stop());
  EXPECT_EQ(arm.lifecycle(), Lifecycle::kConfigured);
}

TEST(HalHaptic, SaturationKeepsDirectionAndUsesChaiLimits) {
  HapticLimits lim;
  EXPECT_DOUBLE_EQ(lim.max_force, 12.0);
  EXPECT_DOUBLE_EQ(lim.max_torque, 0.2);
  EXPECT_DOUBLE_EQ(lim.max_gripper_force, 8.0);
  EXPECT_DOUBLE_EQ(lim.workspace_radius, 0.075);
  HapticCommand c;
  c.force = Eigen::Vector3d(30.0, 40.0, 0.0);  // 50 N
  c.torque = Eigen::Vector3d(0.0, 0.0, -1.0);
  c.gripper_force = -20.0;
  bool clipped;
  {
    rt::AllocationScope scope;
    clipped = saturate(c, lim);
    EXPECT_EQ(scope.count(), 0u);
  }
  EXPECT_TRUE(clipped);
  EXPECT_NEAR(c.force.norm(), 12.0, 1e-12);
  EXPECT_NEAR(c.force.x() / c.force.y(), 0.75, 1e-12);
  EXPECT_NEAR(c.torque.z(), -0.2, 1e-12);
  EXPECT_DOUBLE_EQ(c.gripper_force, -8.0);
  HapticCommand small;
  small.force = Eigen::Vector3d(1.0, 0.0, 0.0);
  EXPECT_FALSE(saturate(small, lim));
}

TEST(HalArm, PandaLimitsMatchFciTable) {
  const ArmLimits l = pandaLimits();
  EXPECT_DOUBLE_EQ(l.q_max(5), 3.7525);
  EXPECT_DOUBLE_EQ(l.q_min(3), -3.0718);
  EXPECT_DOUBLE_EQ(l.tau_max(3), 87.0);
  EXPECT_DOUBLE_EQ(l.tau_max(4), 12.0);
  EXPECT_DOUBLE_EQ(l.dq_max(6), 2.61);
}

}  // namespace
}  // namespace bimanual::hal
