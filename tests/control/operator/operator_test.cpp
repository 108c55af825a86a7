// Operator interface (eq. 6) against its formulas: pose and twist modes, clutch, mode switches,
// force feedback and its scaling for a transport delay.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>

#include "bimanual/control/math/lie.hpp"
#include "bimanual/control/operator/operator_interface.hpp"
#include "error_of.hpp"

namespace bimanual {
namespace {

struct OpFixture : ::testing::Test {
  op::OperatorConfig cfg;
  op::OperatorInterface opi;
  std::array<op::DeviceInput, 2> dev;
  op::RobotFeedback fb;
  op::OperatorTargets t;
  std::array<op::DeviceForce, 2> f;
  SE3 L0{Matrix3::Identity(), Vector3(0.5, 0.2, 0.4)},
      R0{Matrix3::Identity(), Vector3(0.5, -0.2, 0.4)};
  void SetUp() override {
    cfg.device[0].scale_linear = cfg.device[1].scale_linear = 2.0;
    opi.configure(cfg);
    ASSERT_TRUE(op::ok(opi.reset(L0, R0, dev)));
    fb.X_W_hand_adapted = {L0, R0};
  }
  void step() { opi.step(dev, fb, t, f); }
};

TEST_F(OpFixture, PoseModeAddsTheScaledDisplacementToTheReference) {
  dev[0].X_base_dev.p = Vector3(0.01, -0.02, 0.03);
  dev[0].X_base_dev.R = lie::so3Exp(Vector3(0, 0, 0.1));
  step();
  EXPECT_LT((t.X_W_L.p - (L0.p + 2.0 * Vector3(0.01, -0.02, 0.03))).norm(), 1e-12);
  EXPECT_LT((lie::so3Log(t.X_W_L.R) - Vector3(0, 0, 0.1)).norm(), 1e-12);
  EXPECT_TRUE(t.X_W_R.isApprox(R0));
}

TEST_F(OpFixture, ConfigureNamesTheBadFieldAndResetRefusesNonFiniteInput) {
  op::OperatorConfig bad = cfg;
  bad.bimanual_device = 2;
  op::OperatorInterface other;
  EXPECT_EQ(test::errorOf([&] { other.configure(bad); }),
            "operator: bimanual_device must be 0 or 1");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  SE3 L_nan = L0;
  L_nan.p.x() = nan;
  EXPECT_EQ(opi.reset(L_nan, R0, dev), op::Status::kNonFiniteTarget);
  std::array<op::DeviceInput, 2> dev_nan = dev;
  dev_nan[1].twist(2) = nan;
  EXPECT_EQ(opi.reset(L0, R0, dev_nan), op::Status::kNonFiniteDevice);
  EXPECT_STREQ(op::toString(op::Status::kNonFiniteDevice),
               "operator: a device reading to anchor on is not finite");
  step();  // the refused resets changed nothing
  EXPECT_TRUE(t.X_W_L.isApprox(L0));
  EXPECT_TRUE(t.X_W_R.isApprox(R0));
}

TEST_F(OpFixture, TwistModeIntegratesTheDisplacement) {
  opi.setCommandModes(0, op::CommandMode::kPose, op::CommandMode::kTwist, dev);  // hybrid
  dev[0].X_base_dev.p = Vector3(0.01, 0, 0);
  for (int n = 0; n < 1000; ++n) step();  // rate 2 /s * 0.01 m = 0.02 m/s for 1 s
  EXPECT_NEAR(t.X_W_L.p.x(), L0.p.x() + 0.02, 1e-12);
  // Back at the centre the target stays where it got to: the workspace is re-indexed.
  dev[0].X_base_dev.p.setZero();
  step();
  EXPECT_NEAR(t.X_W_L.p.x(), L0.p.x() + 0.02, 1e-12);
}

TEST_F(OpFixture, TwistModeHasADeadBandAtRest) {
  opi.setCommandModes(0, op::CommandMode::kTwist, op::CommandMode::kTwist, dev);
  // A handle at rest off its centre (0.5 mm, 5 mrad: inside the 1 mm and 10 mrad dead band) for
  // 60 s commands nothing.
  dev[0].X_base_dev.p = Vector3(0.0003, -0.0004, 0.0);
  dev[0].X_base_dev.R = lie::so3Exp(Vector3(0.0, 0.005, 0.0));
  for (int n = 0; n < 60000; ++n) step();
  EXPECT_LT((t.X_W_L.p - L0.p).norm(), 1e-12);
  EXPECT_TRUE(t.X_W_L.R.isApprox(L0.R, 1e-12));
  // Beyond it the whole displacement counts: 1.1 mm gives 2 /s * 1.1 mm.
  dev[0].X_base_dev = SE3{Matrix3::Identity(), Vector3(0.0011, 0.0, 0.0)};
  for (int n = 0; n < 1000; ++n) step();
  EXPECT_NEAR(t.X_W_L.p.x() - L0.p.x(), 2.0 * 0.0011, 1e-12);
}

TEST_F(OpFixture, AStationObjectTargetIsTheTargetAndTheDeviceGoesOnFromIt) {
  const SE3 X_W_O{Matrix3::Identity(), 0.5 * (L0.p + R0.p)};
  opi.setOperationMode(op::OperationMode::kBimanual, X_W_O, dev);
  dev[1].X_base_dev.p = Vector3(0.0, 0.0, 0.01);  // the device is off its centre (pose mode)
  step();
  EXPECT_NEAR(t.X_W_O.p.z() - X_W_O.p.z(), 0.02, 1e-12);
  const SE3 station{lie::so3Exp(Vector3(0.0, 0.0, 0.2)), Vector3(0.55, 0.05, 0.45)};
  opi.setObjectTarget(station, dev);
  step();  // the device where it was: the station's target holds, no jump back
  EXPECT_TRUE(t.X_W_O.isApprox(station, 1e-12));
  EXPECT_TRUE(t.X_W_L.isApprox(station * (X_W_O.inverse() * L0), 1e-9)) << "the grasp is kept";
  dev[1].X_base_dev.p.z() += 0.005;  // and its next motion moves on from there
  step();
  EXPECT_NEAR(t.X_W_O.p.z() - station.p.z(), 2.0 * 0.005, 1e-12);
  // In independent mode an object target means nothing.
  opi.setOperationMode(op::OperationMode::kIndependent, t.X_W_O, dev);
  const SE3 L = t.X_W_L;
  opi.setObjectTarget(X_W_O, dev);
  step();
  EXPECT_TRUE(t.X_W_L.isApprox(L, 1e-12));
}

TEST_F(OpFixture, ClutchReindexesWithoutJumps) {
  dev[0].X_base_dev.p = Vector3(0.03, 0, 0);
  step();
  const SE3 before = t.X_W_L;
  dev[0].clutch = true;
  for (int n = 0; n < 100; ++n) {
    dev[0].X_base_dev.p.x() = 0.03 - 0.0003 * n;  // operator moves back to the centre
    step();
    EXPECT_TRUE(t.X_W_L.isApprox(before, 1e-12));
  }
  dev[0].clutch = false;
  step();
  EXPECT_LT((t.X_W_L.p - before.p).norm(), 1e-12);  // released where it froze: no jump
  dev[0].X_base_dev.p.x() += 0.01;
  step();
  EXPECT_NEAR(t.X_W_L.p.x() - before.p.x(), 2.0 * 0.01, 1e-12);  // moves from the new index
}

TEST_F(OpFixture, SwitchingModesNeverJumpsTheTargets) {
  dev[0].X_base_dev.p = Vector3(0.02, 0.01, 0);
  dev[1].X_base_dev.p = Vector3(-0.01, 0.0, 0.02);
  dev[1].X_base_dev.R = lie::so3Exp(Vector3(0.2, 0, 0));
  step();
  SE3 L = t.X_W_L, R = t.X_W_R;
  opi.setCommandModes(1, op::CommandMode::kTwist, op::CommandMode::kTwist, dev);
  dev[1].X_base_dev = SE3{};  // no displacement in twist mode: nothing moves
  step();
  EXPECT_TRUE(t.X_W_R.isApprox(R, 1e-12));
  opi.setCommandModes(1, op::CommandMode::kPose, op::CommandMode::kPose, dev);
  step();
  EXPECT_TRUE(t.X_W_R.isApprox(R, 1e-12));
  // Independent -> bimanual: the object target is the object's pose now, hands unchanged.
  const SE3 X_W_O{Matrix3::Identity(), 0.5 * (L.p + t.X_W_R.p)};
  R = t.X_W_R;
  opi.setOperationMode(op::OperationMode::kBimanual, X_W_O, dev);
  step();
  EXPECT_TRUE(t.X_W_L.isApprox(L, 1e-12));
  EXPECT_TRUE(t.X_W_R.isApprox(R, 1e-12));
  EXPECT_TRUE(t.X_W_O.isApprox(X_W_O, 1e-12));
  // Device 1 now moves the object; both hands follow rigidly.
  dev[1].X_base_dev.p = Vector3(0, 0, 0.01);
  step();
  EXPECT_NEAR(t.X_W_O.p.z() - X_W_O.p.z(), 2.0 * 0.01, 1e-12);  // scale 2
  EXPECT_NEAR(t.X_W_L.p.z() - L.p.z(), 2.0 * 0.01, 1e-12);
  EXPECT_NEAR(t.X_W_R.p.z() - R.p.z(), 2.0 * 0.01, 1e-12);
  // And back to independent: no jump either.
  L = t.X_W_L;
  R = t.X_W_R;
  opi.setOperationMode(op::OperationMode::kIndependent, t.X_W_O, dev);
  step();
  EXPECT_TRUE(t.X_W_L.isApprox(L, 1e-12));
  EXPECT_TRUE(t.X_W_R.isApprox(R, 1e-12));
}

TEST_F(OpFixture, FeedbackPullsTowardsTheAdaptedPoseAndSaturates) {
  step();
  // SEIKO could only reach 2 cm short of the command along x.
  fb.X_W_hand_adapted[0].p = t.X_W_L.p - Vector3(0.02, 0, 0);
  step();
  EXPECT_NEAR(f[0].force.x(), -100.0 * 0.02, 1e-9);
  EXPECT_FALSE(f[0].saturated);
  fb.X_W_hand_adapted[0].p = t.X_W_L.p - Vector3(0.5, 0.5, 0);
  fb.X_W_hand_adapted[0].R = lie::so3Exp(Vector3(0, 1.0, 0));
  step();
  EXPECT_NEAR(f[0].force.norm(), 12.0, 1e-12);
  EXPECT_NEAR(f[0].torque.norm(), 0.2, 1e-12);
  EXPECT_TRUE(f[0].saturated);
  EXPECT_LT(f[0].force.x(), 0.0);
  // Centring spring in twist mode.
  opi.setCommandModes(1, op::CommandMode::kTwist, op::CommandMode::kTwist, dev);
  dev[1].X_base_dev.p = Vector3(0.01, 0, 0);
  fb.X_W_hand_adapted[1] = t.X_W_R;
  step();
  fb.X_W_hand_adapted[1] = t.X_W_R;
  step();
  EXPECT_NEAR(f[1].force.x(), -200.0 * 0.01, 0.01);  // + the 2e-5 m the target moved meanwhile
}

// Devices behind a round trip T: springs and dampers scaled by min(1, budget / (k_total T + b)).
TEST(OperatorFeedbackDelay, GainsScaleWithTheRoundTripAndAreUnchangedWithoutIt) {
  op::FeedbackConfig f;  // 200 N/m centring + 100 N/m gap, 5 N*s/m; 0.5 + 1 N*m/rad, 0.01
  const op::FeedbackConfig same = op::delayScaledFeedback(f);
  EXPECT_EQ(same.centring_linear, f.centring_linear);
  EXPECT_EQ(same.damping_angular, f.damping_angular);
  f.round_trip_delay = 0.01;  // (300 * 0.01 + 5) = 8 <= 10: unchanged
  EXPECT_EQ(op::delayScaledFeedback(f).limit_linear, 100.0);
  f.round_trip_delay = 0.1;
  const op::FeedbackConfig g = op::delayScaledFeedback(f);
  const double s_lin = 10.0 / (300.0 * 0.1 + 5.0);
  const double s_ang = 0.015 / (1.5 * 0.1 + 0.01);
  EXPECT_DOUBLE_EQ(g.centring_linear, 200.0 * s_lin);
  EXPECT_DOUBLE_EQ(g.limit_linear, 100.0 * s_lin);
  EXPECT_DOUBLE_EQ(g.damping_linear, 5.0 * s_lin);
  EXPECT_DOUBLE_EQ(g.centring_angular, 0.5 * s_ang);
  EXPECT_DOUBLE_EQ(g.limit_angular, 1.0 * s_ang);
  EXPECT_NEAR(g.limit_linear * f.round_trip_delay + g.centring_linear * f.round_trip_delay +
                  g.damping_linear,
              10.0, 1e-12);
  EXPECT_EQ(g.max_force, f.max_force);  // the device limits stay
}

}  // namespace
}  // namespace bimanual
