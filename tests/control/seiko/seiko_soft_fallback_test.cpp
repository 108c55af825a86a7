// SEIKO's soft fallback (SeikoConfig::soft_fallback, docs/seiko.md "Degrading gracefully"): a QP
// that becomes infeasible while the object is held does not freeze the plan. The rows that may
// give (contact families, configured torque limits) give by the grasp check's slack, the object's
// equilibrium and the grasp closure are kept, the diagnosis names what gave, and the normal QP
// takes over again once the conflict is gone. Quasi-static on the model: the box of the other
// SEIKO tests, held at the shipped grasp, made infeasible mid-run by a heavier object (a load put
// on it) or by a friction estimate lowered by the operator.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "bimanual/control/math/lie.hpp"
#include "seiko_fixture.hpp"

namespace bimanual::seiko {
namespace {

using test::box;
using test::Scene;

class SoftFallback : public ::testing::Test {
 protected:
  Seiko make(bool soft) {
    cfg_.soft_fallback = soft;
    return test::heldBox(scene_, cfg_);
  }
  // `cycles` steps at the current target; counts the soft and the failed ones.
  void run(Seiko& s, int cycles) {
    soft_ = failed_ = 0;
    for (int k = 0; k < cycles; ++k) {
      const SeikoOutput& o = s.step();
      if (o.soft) ++soft_;
      if (!o.success) ++failed_;
    }
  }
  static double normalForce(const Seiko& s, Hand h) { return s.lambda(h)(5); }

  Scene scene_;
  SeikoConfig cfg_;
  int soft_ = 0, failed_ = 0;
};

// 3 kg -> 14 kg: the pads carry at most 2 * mu * f_max = 120 N (12.2 kg) within their force limit.
TEST_F(SoftFallback, AnObjectTooHeavyForTheFrictionStaysHeldAndTheReasonIsNamed) {
  Seiko s = make(true);
  const SE3 X0 = s.objectPose();
  ASSERT_TRUE(s.setObjectModel(box(14.0)).ok());
  run(s, 1);
  EXPECT_EQ(s.output().diagnosis.limit, GraspLimit::kFriction);
  EXPECT_EQ(s.output().diagnosis.hand, kRight);  // the cheaper to widen of two equal pads
  run(s, 999);
  const SeikoOutput& o = s.output();
  char why[96];
  describe(o.diagnosis, why, sizeof why);
  const double moved = (s.objectPose().p - X0.p).norm();
  const double turned = lie::so3Log(s.objectPose().R * X0.R.transpose()).norm();
  std::printf(
      "      14 kg: %d of 1000 cycles soft, %d failed; %s; normal forces %.1f, %.1f N; the "
      "object moved %.4f m, turned %.4f rad\n",
      soft_ + 1, failed_, why, normalForce(s, kLeft), normalForce(s, kRight), moved, turned);
  // The fallback does not swing the object to make its pads carry the weight (docs/seiko.md).
  EXPECT_LT(moved, 0.005);
  EXPECT_LT(turned, 0.01);
  EXPECT_EQ(failed_, 0);
  EXPECT_EQ(soft_, 999);
  EXPECT_EQ(o.sqp_stop, SqpStop::kSoftFallback);
  EXPECT_EQ(o.consecutive_failures, 0);
  EXPECT_EQ(o.consecutive_soft, 1000);
  EXPECT_EQ(o.diagnosis.limit, GraspLimit::kFriction);
  EXPECT_NEAR(o.diagnosis.excess, 0.5 * (14.0 * 9.81 - 120.0), 0.1);  // per pad, N
  // The object is held in the plan: in equilibrium, the grasp closed, squeezed to the force limit.
  EXPECT_LT(o.equilibrium_residual, 1e-6);
  EXPECT_LT(o.closure_error, 1e-6);
  for (Hand h : {kLeft, kRight}) {
    EXPECT_GT(normalForce(s, h), 0.95 * cfg_.object.contact.f_max);
    EXPECT_LT(normalForce(s, h), 1.05 * cfg_.object.contact.f_max + 1.0);
  }
  // Never the actuators' limits.
  for (Hand h : {kLeft, kRight}) {
    const model::ArmModel& m = h == kLeft ? scene_.left : scene_.right;
    EXPECT_TRUE((s.staticTorque(h).cwiseAbs().array() <= m.tau_max.array()).all());
  }
  // The load taken off again: the normal QP plans, nothing soft, no diagnosis left.
  ASSERT_TRUE(s.setObjectModel(box(3.0)).ok());
  run(s, 200);
  EXPECT_EQ(failed_, 0);
  EXPECT_LT(soft_, 50);
  run(s, 100);
  EXPECT_EQ(soft_, 0);
  EXPECT_TRUE(s.output().diagnosis.holdable());
  EXPECT_EQ(s.output().consecutive_soft, 0);
}

// The same load without the fallback: the plan is frozen (every cycle fails), which the control
// loop turns into a seiko_failure fault after 20 cycles.
TEST_F(SoftFallback, WithoutItTheSameLoadFreezesThePlan) {
  Seiko s = make(false);
  const Vector14 q = s.q();
  ASSERT_TRUE(s.setObjectModel(box(14.0)).ok());
  run(s, 100);
  EXPECT_EQ(failed_, 100);
  EXPECT_EQ(soft_, 0);
  EXPECT_EQ(s.output().consecutive_failures, 100);
  EXPECT_EQ(s.output().diagnosis.limit, GraspLimit::kFriction);
  EXPECT_EQ(s.q(), q);
}

// 40 kg: the shoulders cannot carry it even at the actuators' limits. The soft fallback does not
// go beyond them: every cycle fails (the loop's seiko_failure fault follows), with the reason.
TEST_F(SoftFallback, BeyondWhatTheActuatorsCanHoldTheCycleFailsWithTheReason) {
  Seiko s = make(true);
  const Vector14 q = s.q();
  ASSERT_TRUE(s.setObjectModel(box(40.0)).ok());
  run(s, 50);
  char why[96];
  describe(s.output().diagnosis, why, sizeof why);
  std::printf("      40 kg: %d of 50 cycles failed: %s\n", failed_, why);
  EXPECT_EQ(failed_, 50);
  EXPECT_EQ(soft_, 0);
  EXPECT_EQ(s.output().sqp_stop, SqpStop::kFailed);
  EXPECT_FALSE(s.output().diagnosis.holdable());
  EXPECT_NE(s.output().diagnosis.limit, GraspLimit::kUnsolved);
  EXPECT_EQ(s.q(), q);
}

// The planning friction lowered from 0.4 to 0.08 while holding 3 kg: 184 N of squeeze per pad
// would be needed. The target then asks for a move of 10 cm: the plan still follows it (the soft
// QP keeps the cost), held, and the friction's excess does not grow.
TEST_F(SoftFallback, ALoweredFrictionEstimateKeepsTheObjectHeldWhileItMoves) {
  Seiko s = make(true);
  ObjectModel slippery = box(3.0);
  slippery.contact.mu = 0.08;
  ASSERT_TRUE(s.setObjectModel(slippery).ok());
  run(s, 100);
  ASSERT_EQ(failed_, 0);
  ASSERT_EQ(soft_, 100);
  const double excess = s.output().diagnosis.excess;
  EXPECT_EQ(s.output().diagnosis.limit, GraspLimit::kFriction);
  SE3 X = s.objectPose();
  const double x0 = X.p.x();
  X.p.x() += 0.1;
  ASSERT_TRUE(s.setObjectTarget(X).ok());
  run(s, 3000);
  std::printf(
      "      mu 0.08: friction over by %.2f N at first, %.2f N after the move; x moved %.3f m\n",
      excess, s.output().diagnosis.excess, s.objectPose().p.x() - x0);
  EXPECT_EQ(failed_, 0);
  EXPECT_GT(s.objectPose().p.x() - x0, 0.05);
  EXPECT_LT(s.output().equilibrium_residual, 1e-6);
  EXPECT_LE(s.output().diagnosis.excess, excess + 0.05);
}

}  // namespace
}  // namespace bimanual::seiko
