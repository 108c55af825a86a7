// Infeasible and invalid input: random unreachable object targets never take the state outside the
// joint, velocity, torque and contact limits; non-finite input is rejected with an error and the
// old value kept; a failed QP holds the state.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

#include "error_of.hpp"
#include "seiko_fixture.hpp"

namespace bimanual::seiko {
namespace {

using test::box;
using test::graspBox;
using test::kBoxWidth;
using test::Scene;

Matrix3 randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  return q.toRotationMatrix();
}

TEST(SeikoRobustness, RandomInfeasibleTargetsKeepTheStateInsideTheLimits) {
  Scene s;
  SeikoConfig cfg;
  cfg.object = box(4.0);
  Seiko seiko(s.left, s.right, cfg);
  ASSERT_TRUE(
      graspBox(s, seiko, Vector3(0.45, test::kMidY, 0.35), Vector3(0.02, 0.0, 0.5 * kBoxWidth)));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const SE3 home = seiko.objectPose();
  int failures = 0, steps = 0;
  double worst_q = -1e9, worst_dq = -1e9, worst_tau = -1e9, worst_contact = 1e9;
  for (int trial = 0; trial < 60; ++trial) {
    SE3 target = home;
    switch (trial % 4) {
      case 0:  // far away
        target.p = Vector3(3.0 * u(rng), 3.0 * u(rng), 3.0 * u(rng));
        break;
      case 1:  // behind the robots
        target.p = Vector3(-0.8 + 0.2 * u(rng), test::kMidY + u(rng), 0.3 + 0.3 * u(rng));
        break;
      case 2:  // huge rotation in place
        target.R = randomRotation(rng);
        break;
      default:  // both
        target.p = Vector3(2.0 * u(rng), 2.0 * u(rng), 2.0 * u(rng));
        target.R = randomRotation(rng);
    }
    ASSERT_TRUE(seiko.setObjectTarget(target).ok());
    for (int k = 0; k < 300; ++k) {
      const Vector14 q_before = seiko.q();
      const SeikoOutput& o = seiko.step();
      ++steps;
      if (!o.success) ++failures;
      const Vector14& q = seiko.q();
      ASSERT_TRUE(q.allFinite() && o.lambda_L.allFinite() && o.lambda_R.allFinite());
      for (int i = 0; i < 14; ++i) {
        const model::ArmModel& m = i < 7 ? s.left : s.right;
        const int j = i % 7;
        worst_q = std::max({worst_q, q(i) - m.q_max(j), m.q_min(j) - q(i)});
        worst_dq = std::max(worst_dq, std::abs(q(i) - q_before(i)) - m.dq_max(j) * cfg.dt);
        const double tau = i < 7 ? o.tau_L(j) : o.tau_R(j);
        worst_tau = std::max(worst_tau, std::abs(tau) - cfg.torque_limit_ratio(i) * m.tau_max(j));
      }
      worst_contact =
          std::min({worst_contact, contactWrenchConeMargin(cfg.object.contact, o.lambda_L),
                    contactWrenchConeMargin(cfg.object.contact, o.lambda_R)});
    }
  }
  std::printf(
      "%d steps, %d failed QPs (state held); worst: q beyond limit %.2e rad, dq beyond "
      "limit %.2e rad, torque beyond limit %.2e N*m, contact margin %.2e\n",
      steps, failures, worst_q, worst_dq, worst_tau, worst_contact);
  EXPECT_LE(worst_q, 1e-9);
  EXPECT_LE(worst_dq, 1e-9);
  EXPECT_LE(worst_tau, 1e-3);  // the O(|Δq|^2) linearisation error of the torque
  // The rows hold exactly on λ + Δλ; the equilibrium projection after the step moves λ by the
  // linearisation residual (here up to ~1e-5 N with very fast hand rotations); the next
  // iteration's rows start from the projected λ, so this never accumulates.
  EXPECT_GE(worst_contact, -1e-4);
}

TEST(SeikoRobustness, NonFiniteInputIsRejectedAndTheOldValueKept) {
  Scene s;
  Seiko seiko(s.left, s.right);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  SE3 good = seiko.objectPose();
  good.p.x() += 0.05;
  ASSERT_TRUE(seiko.setObjectTarget(good).ok());
  for (double bad : {nan, inf, -inf}) {
    SE3 t = good;
    t.p.y() = bad;
    const Status r = seiko.setObjectTarget(t);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.code(), StatusCode::kInvalidPose);
    EXPECT_NE(std::string(r.reason()).find("X_W_O_target"), std::string::npos) << r.reason();
    t = good;
    t.R(1, 2) = bad;
    EXPECT_FALSE(seiko.setObjectTarget(t).ok());
  }
  SE3 sheared = good;
  sheared.R(0, 1) += 0.1;  // finite but not a rotation
  EXPECT_FALSE(seiko.setObjectTarget(sheared).ok());
  EXPECT_TRUE(seiko.objectTarget().isApprox(good, 0.0));

  Vector14 q = seiko.q();
  const Vector14 q_old = q;
  q(3) = nan;
  EXPECT_FALSE(seiko.setState(q, Vector6::Zero(), Vector6::Zero()).ok());
  EXPECT_EQ(seiko.q(), q_old);
  Vector6 w = Vector6::Zero();
  w(5) = inf;
  EXPECT_FALSE(seiko.setWrenchTarget(kLeft, w).ok());
  EXPECT_FALSE(seiko.setHandTarget(kRight, sheared).ok());

  SeikoConfig c = seiko.config();
  c.object.contact.mu = -0.1;
  const Status r = seiko.setConfig(c);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.code(), StatusCode::kInvalidValue);
  EXPECT_NE(std::string(r.reason()).find("mu"), std::string::npos) << r.reason();
  EXPECT_DOUBLE_EQ(seiko.config().object.contact.mu, 0.4);
  c = seiko.config();
  c.torque_limit_ratio(1) = 1.5;
  EXPECT_FALSE(seiko.setConfig(c).ok());
  ObjectModel o;
  o.mass = nan;
  EXPECT_FALSE(seiko.setObjectModel(o).ok());
  GraspGeometry g;
  g.p_L_com.x() = nan;
  EXPECT_FALSE(seiko.setGrasp(g).ok());

  // The state moves towards the (kept) valid target and stays finite.
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(seiko.step().success);
  EXPECT_TRUE(seiko.q().allFinite());
}

TEST(SeikoRobustness, ConstructionThrowsNamingTheBadFieldOrFrame) {
  Scene s;
  EXPECT_NO_THROW(Seiko(s.left, s.right, SeikoConfig{}, "panda_pad_contact"));
  SeikoConfig c;
  c.dt = 0.0;
  EXPECT_EQ(bimanual::test::errorOf([&] { Seiko(s.left, s.right, c, "panda_pad_contact"); }),
            "Seiko: SeikoConfig.dt must be finite and > 0 s");
  EXPECT_EQ(
      bimanual::test::errorOf([&] { Seiko(s.left, s.right, SeikoConfig{}, "no_such_frame"); }),
      "Seiko: the left arm model has no operational hand frame 'no_such_frame'");
}

TEST(SeikoRobustness, AFailedSolveHoldsTheState) {
  Scene s;
  SeikoConfig cfg;
  cfg.adaptive_joint_bounds = false;
  Seiko seiko(s.left, s.right, cfg);
  // Joint 4 beyond its upper limit by more than one velocity step: without the adaptive option the
  // joint rows are inconsistent (lower > upper), so the QP is infeasible.
  Vector14 q = seiko.q();
  q(3) = s.left.q_max(3) + 0.1;
  ASSERT_TRUE(seiko.setState(q, Vector6::Zero(), Vector6::Zero()).ok());
  seiko.setMode(Mode::kIndependent);
  for (int k = 1; k <= 3; ++k) {
    const SeikoOutput& o = seiko.step();
    EXPECT_FALSE(o.success);
    EXPECT_NE(o.qp_status, qp::Status::kOptimal);
    EXPECT_EQ(o.consecutive_failures, k);
    EXPECT_EQ(o.step_norm, 0.0);
    EXPECT_EQ(seiko.q(), q);
  }
  // The adaptive option makes the same state solvable, moving joint 4 back inside.
  cfg.adaptive_joint_bounds = true;
  ASSERT_TRUE(seiko.setConfig(cfg).ok());
  const SeikoOutput& o = seiko.step();
  EXPECT_TRUE(o.success);
  EXPECT_EQ(o.consecutive_failures, 0);
  EXPECT_LE(seiko.q()(3), q(3));
}

}  // namespace
}  // namespace bimanual::seiko
