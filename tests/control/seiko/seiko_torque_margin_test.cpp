// The torque rows keep each configured limit's margin (SeikoConfig::torque_margin) in reserve for
// the interaction controller's feedback terms; a torque found beyond its limit is brought back
// under, not held there. Quasi-static on the model: the box translation of
// seiko_experiments_test.cpp, the target pushed along +x far beyond what the shoulders hold.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "seiko_fixture.hpp"

namespace bimanual::seiko {
namespace {

using test::box;
using test::Scene;

constexpr double kDt = 1e-3;
constexpr int kShoulders[] = {1, 8};  // joint 2 of each arm in q

class TorqueMargin : public ::testing::Test {
 protected:
  void SetUp() override {
    cfg_.object = box(5.0);
    cfg_.torque_limit_ratio(1) = cfg_.torque_limit_ratio(8) = 0.75;
  }
  Seiko make(double margin) {
    cfg_.torque_margin = margin;
    return test::heldBox(scene_, cfg_);
  }
  // The configured limit (the margin not taken off), N*m.
  double limit(int i) const {
    return cfg_.torque_limit_ratio(i) *
           (i < 7 ? scene_.left.tau_max(i) : scene_.right.tau_max(i - 7));
  }
  // `steps` iterations from `first`, the target moving at 0.1 m/s from `start`: the largest
  // |plan| / configured limit over the shoulders from `judge_from` on.
  double drive(Seiko& s, const SE3& start, int first, int steps, int judge_from = 0) {
    double ratio = 0.0;
    for (int k = first; k < first + steps; ++k) {
      SE3 X = start;
      X.p.x() += 0.1 * kDt * (k + 1);
      EXPECT_TRUE(s.setObjectTarget(X).ok());
      EXPECT_TRUE(s.step().success) << "step " << k;
      if (k < first + judge_from) continue;
      for (int i : kShoulders) {
        const double tau = s.staticTorque(i < 7 ? kLeft : kRight)(i % 7);
        ratio = std::max(ratio, std::abs(tau) / limit(i));
      }
    }
    return ratio;
  }
  Scene scene_;
  SeikoConfig cfg_;
};

TEST_F(TorqueMargin, ThePlanStopsTheMarginShortOfTheConfiguredLimit) {
  Seiko with = make(0.01);
  const double a = drive(with, with.objectPose(), 0, 8000);
  Seiko without = make(0.0);
  const double b = drive(without, without.objectPose(), 0, 8000);
  std::printf(
      "      the shoulders' plan at the bind: %.4f of the configured limit with a 1 %% margin, "
      "%.4f without\n",
      a, b);
  EXPECT_NEAR(a, 0.99, 1e-3) << "the limit binds inside the workspace, the margin short of it";
  EXPECT_NEAR(b, 1.0, 1e-3);
}

// At the bind the shoulders' limits are lowered from 0.75 to 0.70 of the actuators': the torque
// is then beyond its new limit, and within 2 s it is back under it (the adaptive bound alone
// would only keep it from going further out).
TEST_F(TorqueMargin, ATorqueFoundBeyondItsLimitIsBroughtBackUnder) {
  Seiko s = make(0.0);
  const SE3 start = s.objectPose();
  ASSERT_GT(drive(s, start, 0, 6000), 0.999) << "the shoulder bound";
  cfg_.torque_limit_ratio(1) = cfg_.torque_limit_ratio(8) = 0.70;
  ASSERT_TRUE(s.setConfig(cfg_).ok());
  const double lowered = drive(s, start, 6000, 10);
  const double later = drive(s, start, 6010, 2000, /*judge_from=*/1000);
  std::printf("      the limit lowered by 7 %% at the bind: plan/limit %.4f, after 1-2 s %.4f\n",
              lowered, later);
  EXPECT_GT(lowered, 1.05) << "the torque was beyond the new limit";
  EXPECT_LE(later, 1.0 + 1e-3);
}

TEST_F(TorqueMargin, AMarginOutsideItsRangeIsRefused) {
  SeikoConfig c = cfg_;
  c.torque_margin = 0.5;
  const Status st = validate(c);
  EXPECT_FALSE(st.ok());
  EXPECT_STREQ(st.reason(), "SeikoConfig.torque_margin must be in [0, 0.5)");
}

}  // namespace
}  // namespace bimanual::seiko
