// State estimator, admittance (eqs. 9-10) and operator interface (eq. 6) against their formulas.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "bimanual/control/admittance/admittance.hpp"
#include "bimanual/control/admittance/state_estimator.hpp"
#include "bimanual/control/math/lie.hpp"
#include "bimanual/control/operator/operator_interface.hpp"
#include "error_of.hpp"

namespace bimanual {
namespace {

const Vector3 kG(0, 0, -9.81);

// Object of 3 kg between two hands 0.3 m apart along world y, hands' z pointing into the object.
struct Grasp {
  SE3 X_W_O{lie::so3Exp(Vector3(0.1, -0.2, 0.3)), Vector3(0.5, 0.0, 0.4)};
  SE3 X_W_L, X_W_R;
  Grasp() {
    X_W_L = X_W_O * SE3{lie::so3Exp(Vector3(-kPiHalf(), 0, 0)), Vector3(0, 0.15, 0)};
    X_W_R = X_W_O * SE3{lie::so3Exp(Vector3(kPiHalf(), 0, 0)), Vector3(0, -0.15, 0)};
  }
  static double kPiHalf() { return 1.5707963267948966; }
  // Wrench (on the hand, in the hand frame) of a world force f_W applied at the hand origin.
  static Vector6 onHand(const SE3& X_W_H, const Vector3& f_W) {
    Vector6 w = Vector6::Zero();
    w.tail<3>() = X_W_H.R.transpose() * f_W;
    return w;
  }
};

TEST(StateEstimator, StillObjectReadsZeroAndAPushReadsThePush) {
  const Grasp g;
  const double m = 3.0;
  // Each hand carries half the weight (the object pushes each hand down with m g / 2).
  Vector6 lL = Grasp::onHand(g.X_W_L, 0.5 * m * kG), lR = Grasp::onHand(g.X_W_R, 0.5 * m * kG);
  auto w = admittance::estimateObjectWrench(g.X_W_O, g.X_W_L, lL, g.X_W_R, lR, m, kG);
  EXPECT_LT(w.lambda_O.norm(), 1e-12);
  // A person pushes the object's CoM with h: the hands carry h too (half each, symmetric).
  const Vector3 h(4.0, -2.0, 1.0);
  lL += Grasp::onHand(g.X_W_L, 0.5 * h);
  lR += Grasp::onHand(g.X_W_R, 0.5 * h);
  w = admittance::estimateObjectWrench(g.X_W_O, g.X_W_L, lL, g.X_W_R, lR, m, kG);
  EXPECT_LT((w.lambda_OW.tail<3>() - h).norm(), 1e-12);
  EXPECT_LT(w.lambda_OW.head<3>().norm(), 1e-12);
  EXPECT_LT((w.lambda_O.tail<3>() - g.X_W_O.R.transpose() * h).norm(), 1e-12);
  // A pure twisting push shows up as a torque: opposite forces on the two hands along x.
  const Vector6 tL = Grasp::onHand(g.X_W_L, Vector3(1.0, 0, 0));
  const Vector6 tR = Grasp::onHand(g.X_W_R, Vector3(-1.0, 0, 0));
  w = admittance::estimateObjectWrench(g.X_W_O, g.X_W_L, tL, g.X_W_R, tR, 0.0, kG);
  const Vector3 expected = (g.X_W_L.p - g.X_W_O.p).cross(Vector3(1, 0, 0)) +
                           (g.X_W_R.p - g.X_W_O.p).cross(Vector3(-1, 0, 0));
  EXPECT_LT((w.lambda_OW.head<3>() - expected).norm(), 1e-12);
}

admittance::AdmittanceConfig freeConfig() {
  admittance::AdmittanceConfig c;
  c.bound_by_feasibility = false;
  c.max_dtwist_angular = c.max_dtwist_linear = 1e9;
  return c;
}

TEST(Admittance, GivenWrenchIntegratesEq9) {
  auto c = freeConfig();
  c.spring_damper = false;
  admittance::Admittance adm;
  adm.init(c, SE3{});
  admittance::AdmittanceInput in;
  in.lambda_ext_OW << 0, 0, 0.5, 10.0, 0, 0;
  in.lambda_adm_d << 0, 0, 0, 4.0, 0, 0;
  adm.step(in);
  EXPECT_NEAR(adm.acceleration()[3], (10.0 - 4.0) / 5.0, 1e-12);
  EXPECT_NEAR(adm.acceleration()[2], 0.5 / 0.5, 1e-12);
  EXPECT_NEAR(adm.twist()[3], 1.2e-3, 1e-15);
  EXPECT_NEAR(adm.target().p.x(), 1.2e-6, 1e-18);  // semi-implicit: new twist * dt
}

TEST(Admittance, SpringDamperSettlesAtTheDesiredPoseOffsetByForceOverStiffness) {
  admittance::Admittance adm;
  const auto c = freeConfig();
  adm.init(c, SE3{});
  admittance::AdmittanceInput in;
  in.X_W_O_desired.p = Vector3(0.1, 0, 0);
  in.lambda_ext_OW << 0, 0, 0.2, 0, 4.0, 0;  // 4 N along y, 0.2 N*m about z
  for (int n = 0; n < 20000; ++n) adm.step(in);
  EXPECT_NEAR(adm.target().p.x(), 0.1, 1e-9);
  EXPECT_NEAR(adm.target().p.y(), 4.0 / 200.0, 1e-9);
  EXPECT_NEAR(lie::so3Log(adm.target().R).z(), 0.2 / 10.0, 1e-9);
  EXPECT_LT(adm.twist().norm(), 1e-9);
}

TEST(Admittance, TwistChangeIsBoundedByTheFeasibilitySphereAndTheHardCaps) {
  admittance::AdmittanceConfig c;  // bound_by_feasibility = true
  admittance::Admittance adm;
  adm.init(c, SE3{});
  admittance::AdmittanceInput in;
  in.lambda_ext_OW << 0, 0, 0, 50.0, 0, 0;  // 10 m/s^2 -> 0.01 m/s per cycle unbounded
  in.X_W_O_desired = SE3{};
  in.X_W_O_adapted.p = Vector3(2e-6, 0, 0);  // sphere: 2e-6 m / 1 ms = 2e-3 m/s per cycle
  adm.step(in);
  EXPECT_NEAR(adm.twist()[3], 2e-3, 1e-15);
  EXPECT_EQ(adm.boundedCycles(), 1u);
  // Literal reading: no gap, no change (documented in docs/admittance.md).
  adm.reset(SE3{});
  in.X_W_O_adapted = SE3{};
  adm.step(in);
  EXPECT_EQ(adm.twist()[3], 0.0);
  // Hard cap (13 m/s^2 * 1 ms) when the sphere is large.
  adm.reset(SE3{});
  in.X_W_O_adapted.p = Vector3(1.0, 0, 0);
  in.lambda_ext_OW << 0, 0, 0, 500.0, 0, 0;
  adm.step(in);
  EXPECT_NEAR(adm.twist()[3], 13e-3, 1e-15);
}

TEST(Admittance, InitNamesTheBadField) {
  admittance::AdmittanceConfig c;
  c.inertia[4] = 0.0;
  admittance::Admittance adm;
  EXPECT_NE(test::errorOf([&] { adm.init(c, SE3{}); }).find("inertia"), std::string::npos);
}

// ---- operator interface -------------------------------------------------------------------------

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
