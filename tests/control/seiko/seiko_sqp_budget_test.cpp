// SEIKO's SQP iterations per cycle (SeikoConfig::sqp): more iterations converge the plan within
// a cycle but never move the joints faster than dq_max * dt over the cycle; the iterations stop
// at the step tolerance, the iteration cap or the time budget, and the output says which.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "error_of.hpp"
#include "seiko_fixture.hpp"

namespace bimanual::seiko {
namespace {

using test::box;
using test::graspBox;
using test::kBoxWidth;
using test::kMidY;
using test::Scene;

class SqpBudget : public ::testing::Test {
 protected:
  Seiko make(int max_iterations, double time_budget, double tolerance, double wrench = 1e-2) {
    SeikoConfig cfg;
    cfg.object = box(3.0);
    cfg.sqp.max_iterations = max_iterations;
    cfg.sqp.time_budget = time_budget;
    cfg.sqp.joint_tolerance = tolerance;
    cfg.sqp.wrench_tolerance = wrench;
    Seiko s(scene_.left, scene_.right, cfg);
    EXPECT_TRUE(graspBox(scene_, s, Vector3(0.45, kMidY, 0.35), Vector3(0, 0, 0.5 * kBoxWidth)));
    return s;
  }
  // The largest |Δq_j| / (dq_max_j dt) of one cycle.
  double velocityRatio(const Vector14& before, const Vector14& after) const {
    double r = 0.0;
    for (int i = 0; i < kJoints; ++i) {
      const double dq_max = i < 7 ? scene_.left.dq_max(i) : scene_.right.dq_max(i - 7);
      r = std::max(r, std::abs(after(i) - before(i)) / (dq_max * 1e-3));
    }
    return r;
  }
  Scene scene_;
};

// A target 20 cm away: each cycle moves as far as the velocity rows allow, no further, with up
// to 8 QPs per cycle.
TEST_F(SqpBudget, ManyIterationsNeverExceedTheJointVelocityLimitsOverACycle) {
  Seiko s = make(8, 0.0, 1e-9, 1e-9);
  SE3 far = s.objectPose();
  far.p.x() += 0.2;
  ASSERT_TRUE(s.setObjectTarget(far).ok());
  double worst = 0.0;
  int most = 0, several = 0;
  for (int k = 0; k < 300; ++k) {
    const Vector14 before = s.q();
    const SeikoOutput& o = s.step();
    ASSERT_TRUE(o.success) << "cycle " << k;
    worst = std::max(worst, velocityRatio(before, s.q()));
    most = std::max(most, o.sqp_iterations);
    if (o.sqp_iterations > 1) ++several;
    EXPECT_NEAR(o.step_norm_q, (s.q() - before).cwiseAbs().maxCoeff(), 1e-15);
  }
  std::printf(
      "far target, 8 QPs a cycle at most: up to %d QPs, %d of 300 cycles with more than "
      "one; largest |dq| %.9f of dq_max dt\n",
      most, several, worst);
  EXPECT_LE(worst, 1.0 + 1e-9);
  EXPECT_GT(worst, 0.99) << "the velocity rows bind: the target is far";
  EXPECT_GT(several, 0);
}

// One iteration a cycle and several reach the same place at the same joint speed: what the extra
// iterations buy is a converged plan each cycle (equilibrium, wrench distribution), not speed.
// Held still, the joints settle within a few cycles; then one QP a cycle meets both tolerances
// (the wrench distribution still creeps on by ~1e-3 N a cycle, inside the wrench tolerance).
TEST_F(SqpBudget, AtRestOneIterationConvergesAndTheStopSaysSo) {
  Seiko s = make(8, 0.0, 1e-6);
  for (int k = 0; k < 50; ++k) s.step();
  const SeikoOutput& o = s.step();
  EXPECT_TRUE(o.success);
  EXPECT_EQ(o.sqp_iterations, 1);
  EXPECT_EQ(o.sqp_stop, SqpStop::kConverged);
  EXPECT_STREQ(toString(o.sqp_stop), "converged");
}

TEST_F(SqpBudget, TheCapAndTheTimeBudgetStopTheIterations) {
  Seiko capped = make(3, 0.0, 0.0, 0.0);
  SE3 far = capped.objectPose();
  far.p.x() += 0.2;
  ASSERT_TRUE(capped.setObjectTarget(far).ok());
  const SeikoOutput& c = capped.step();
  EXPECT_EQ(c.sqp_iterations, 3);
  EXPECT_EQ(c.sqp_stop, SqpStop::kIterationCap);

  Seiko timed = make(8, 1e-9, 0.0, 0.0);  // 1 ns: spent after the first QP
  ASSERT_TRUE(timed.setObjectTarget(far).ok());
  const SeikoOutput& t = timed.step();
  EXPECT_EQ(t.sqp_iterations, 1);
  EXPECT_EQ(t.sqp_stop, SqpStop::kTimeBudget);
  EXPECT_STREQ(toString(t.sqp_stop), "time budget");
}

TEST(SqpBudgetConfig, OutOfRangeSettingsAreRefusedInWords) {
  SeikoConfig c;
  c.sqp.max_iterations = 0;
  EXPECT_STREQ(validate(c).reason(), "SeikoConfig.sqp.max_iterations must be in [1, 32]");
  c.sqp.max_iterations = 2;
  c.sqp.time_budget = -1.0;
  EXPECT_STREQ(validate(c).reason(),
               "SeikoConfig.sqp.time_budget must be finite and >= 0 s (0: no time cap)");
  c.sqp.time_budget = 0.0;
  c.sqp.joint_tolerance = std::nan("");
  EXPECT_STREQ(validate(c).reason(), "SeikoConfig.sqp.joint_tolerance must be finite and >= 0 rad");
  c.sqp.joint_tolerance = 1e-6;
  c.sqp.wrench_tolerance = -1.0;
  EXPECT_STREQ(validate(c).reason(), "SeikoConfig.sqp.wrench_tolerance must be finite and >= 0 N");
}

}  // namespace
}  // namespace bimanual::seiko
