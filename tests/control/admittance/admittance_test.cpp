// State estimator (paper §III-B) and admittance (eqs. 9-10) against their formulas.
#include "bimanual/control/admittance/admittance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "bimanual/control/admittance/state_estimator.hpp"
#include "bimanual/control/math/lie.hpp"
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

TEST(Admittance, TwistChangeIsBoundedByTheHardCaps) {
  admittance::Admittance adm;
  adm.init(admittance::AdmittanceConfig{}, SE3{});
  admittance::AdmittanceInput in;
  in.lambda_ext_OW << 0, 0, 0, 500.0, 0, 0;  // 100 m/s^2: 0.1 m/s per cycle unbounded
  adm.step(in);
  EXPECT_NEAR(adm.twist()[3], 13e-3, 1e-15);  // 13 m/s^2 * 1 ms
  EXPECT_EQ(adm.boundedCycles(), 1u);
  in.lambda_ext_OW << 0, 0, 100.0, 0, 0, 0;  // 200 rad/s^2
  adm.reset(SE3{});
  adm.step(in);
  EXPECT_NEAR(adm.twist()[2], 25e-3, 1e-15);  // 25 rad/s^2 * 1 ms
}

// The pose SEIKO can reach (adapted) stays where it is, as at a limit; the desired pose moves with
// the target (a pure push): the target runs ahead of it up to the sphere's radius, then stops
// there. A feasible command (the adapted pose at the target: no gap) is not frozen: it moves
// freely.
TEST(Admittance, ThePushedTargetStopsOnTheFeasibilitySphereAndAFeasibleOneMoves) {
  admittance::AdmittanceConfig c;
  c.spring_damper = false;
  admittance::Admittance adm;
  adm.init(c, SE3{});
  admittance::AdmittanceInput in;
  in.lambda_ext_OW << 0.0, 0.0, 0.05, 2.0, 1.0, 0.0;  // a push along x and y, a twist about z
  for (int n = 0; n < 3000; ++n) adm.step(in);
  const Vector6 lead = lie::poseError(adm.target(), SE3{});
  // On the sphere, past it by at most the crossing cycle's step (|v| dt < 0.2 mm, 0.2 mrad).
  EXPECT_NEAR(lead.tail<3>().norm(), c.feasibility_radius_linear + 1e-4, 1e-4);
  EXPECT_NEAR(lead.head<3>().norm(), c.feasibility_radius_angular + 1e-4, 1e-4);
  EXPECT_LT(adm.twist().tail<3>().dot(lead.tail<3>()), 1e-12);  // no outward motion left
  EXPECT_GT(adm.sphereCycles(), 1000u);
  // The same push with the adapted pose following the target: it moves on, unbounded.
  adm.reset(SE3{});
  for (int n = 0; n < 3000; ++n) {
    in.X_W_O_adapted = adm.target();
    adm.step(in);
  }
  EXPECT_GT(adm.target().p.x(), 1.0);  // 0.4 m/s^2 for 3 s: 1.8 m
  EXPECT_NEAR(adm.target().p.x(), 0.5 * 0.4 * 9.0, 0.01);
}

// Released at the sphere, the spring brings the target back to the desired pose.
TEST(Admittance, AtTheSphereTheSpringStillPullsTheTargetBack) {
  admittance::Admittance adm;
  adm.init(admittance::AdmittanceConfig{}, SE3{});
  admittance::AdmittanceInput in;
  in.lambda_ext_OW << 0, 0, 0, 40.0, 0, 0;  // 40 N / 200 N/m = 0.2 m of spring: beyond 0.02 m
  for (int n = 0; n < 3000; ++n) adm.step(in);
  EXPECT_NEAR(adm.target().p.x(), 0.02 + 1e-4, 1e-4);
  in.lambda_ext_OW.setZero();
  for (int n = 0; n < 5000; ++n) adm.step(in);
  EXPECT_NEAR(adm.target().p.x(), 0.0, 1e-4);
}

TEST(Admittance, InitNamesTheBadField) {
  admittance::AdmittanceConfig c;
  c.inertia[4] = 0.0;
  admittance::Admittance adm;
  EXPECT_NE(test::errorOf([&] { adm.init(c, SE3{}); }).find("inertia"), std::string::npos);
  c = admittance::AdmittanceConfig{};
  c.feasibility_radius_linear = 0.0;
  EXPECT_EQ(test::errorOf([&] { adm.init(c, SE3{}); }),
            "admittance: feasibility_radius_angular and feasibility_radius_linear must be > 0");
}

}  // namespace
}  // namespace bimanual
