// SEIKO's QP blocks against central finite differences of the nonlinear functions they linearise:
// object equilibrium, kinematic closure, static torques, contact rows; plus the constant terms.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "bimanual/control/math/lie.hpp"
#include "seiko_fixture.hpp"

namespace bimanual::seiko {
namespace {

using test::box;
using test::graspBox;
using test::kBoxWidth;
using test::Scene;

constexpr double kH = 1e-6;

// A grasped state moved off the grasp (closure error, off-equilibrium wrenches, unequal arms).
Seiko perturbedGrasp(const Scene& s) {
  SeikoConfig cfg;
  cfg.object = box(3.0);
  Seiko seiko(s.left, s.right, cfg);
  EXPECT_TRUE(
      graspBox(s, seiko, Vector3(0.5, test::kMidY, 0.4), Vector3(0.03, 0.02, 0.5 * kBoxWidth)));
  Vector14 q = seiko.q();
  for (int i = 0; i < 14; ++i) q(i) += 0.01 * std::sin(1.3 * i + 0.4);
  Vector6 lL = seiko.lambda(kLeft), lR = seiko.lambda(kRight);
  lL += (Vector6() << 0.3, -0.2, 0.1, 2.0, -1.0, 5.0).finished();
  lR += (Vector6() << -0.1, 0.4, -0.3, -1.5, 0.5, -3.0).finished();
  EXPECT_TRUE(seiko.setState(q, lL, lR).ok());
  return seiko;
}

void setX(Seiko& seiko, const Vector26& x) {
  ASSERT_TRUE(seiko.setState(x.head<14>(), x.segment<6>(kLambdaL), x.segment<6>(kLambdaR)).ok());
}

Eigen::Matrix<double, 14, 1> torques(const Seiko& s) {
  Eigen::Matrix<double, 14, 1> t;
  t << s.staticTorque(kLeft), s.staticTorque(kRight);
  return t;
}

SE3 relativePose(const Seiko& s) { return s.handPose(kLeft).inverse() * s.handPose(kRight); }

TEST(SeikoMatrices, JacobianBlocksMatchFiniteDifferences) {
  Scene sc;
  Seiko seiko = perturbedGrasp(sc);
  const Vector26 x0 = seiko.stateVector();
  seiko.buildProblem();
  const SeikoQp qp = seiko.problem();
  ASSERT_GT(seiko.closureError().norm(), 1e-4);
  ASSERT_GT(seiko.equilibriumResidual().norm(), 1.0);

  Eigen::Matrix<double, 6, kVars> fd_eq, fd_closure;
  Eigen::Matrix<double, 14, kVars> fd_tau;
  for (int i = 0; i < kVars; ++i) {
    Vector26 xp = x0, xm = x0;
    xp(i) += kH;
    xm(i) -= kH;
    setX(seiko, xp);
    const Vector6 ep = seiko.equilibriumResidual();
    const SE3 Xp = relativePose(seiko);
    const auto tp = torques(seiko);
    setX(seiko, xm);
    const Vector6 em = seiko.equilibriumResidual();
    const SE3 Xm = relativePose(seiko);
    const auto tm = torques(seiko);
    fd_eq.col(i) = (ep - em) / (2 * kH);
    // Left-multiplied rotation rate in L axes and the position rate in L.
    fd_closure.col(i).head<3>() = lie::so3Log(Xp.R * Xm.R.transpose()) / (2 * kH);
    fd_closure.col(i).tail<3>() = (Xp.p - Xm.p) / (2 * kH);
    fd_tau.col(i) = (tp - tm) / (2 * kH);
  }
  setX(seiko, x0);

  const auto eq_block = qp.A_eq.topRows<6>();
  EXPECT_LT((eq_block - fd_eq).cwiseAbs().maxCoeff(), 1e-5) << "equilibrium (eq. 8)\n"
                                                            << eq_block - fd_eq;
  const auto closure_block = qp.A_eq.bottomRows<6>();
  EXPECT_LT((closure_block - fd_closure).cwiseAbs().maxCoeff(), 1e-6) << "closure\n"
                                                                      << closure_block - fd_closure;
  const auto tau_block = qp.C.middleRows<14>(kTorqueRow0);
  EXPECT_LT((tau_block - fd_tau).cwiseAbs().maxCoeff(), 1e-4 * (1.0 + fd_tau.cwiseAbs().maxCoeff()))
      << "torque rows\n"
      << tau_block - fd_tau;

  // Constant terms: equalities A Δx = -residual; torque bounds are the limits minus the torque.
  EXPECT_LT((qp.b_eq.head<6>() + seiko.equilibriumResidual()).norm(), 1e-12);
  const Vector6 closure = seiko.closureError();
  const double clamp = seiko.config().closure_error_clamp;
  EXPECT_LT((qp.b_eq.segment<3>(6) +
             closure.head<3>().normalized() * std::min(clamp, closure.head<3>().norm()))
                .norm(),
            1e-12);
  EXPECT_LT((qp.b_eq.segment<3>(9) +
             closure.tail<3>().normalized() * std::min(clamp, closure.tail<3>().norm()))
                .norm(),
            1e-12);
  const auto tau = torques(seiko);
  for (int j = 0; j < 14; ++j) {
    const double lim = (1.0 - seiko.config().torque_margin) * seiko.config().torque_limit_ratio(j) *
                       (j < 7 ? sc.left : sc.right).tau_max(j % 7);
    EXPECT_NEAR(qp.ub(kTorqueRow0 + j), std::max(lim - tau(j), 0.0), 1e-12);
    EXPECT_NEAR(qp.lb(kTorqueRow0 + j), std::min(-lim - tau(j), 0.0), 1e-12);
  }
}

TEST(SeikoMatrices, ContactAndJointRowsActOnTheRightVariables) {
  Scene sc;
  Seiko seiko = perturbedGrasp(sc);
  seiko.buildProblem();
  const SeikoQp& qp = seiko.problem();
  ContactRowMatrix A;
  ContactRowVector lo, hi;
  contactWrenchConeRows(seiko.config().object.contact, A, lo, hi);
  for (int h = 0; h < 2; ++h) {
    const int r0 = kContactRow0 + kContactRows * h;
    const int c0 = kLambdaL + 6 * h;
    EXPECT_EQ((qp.C.block<kContactRows, 6>(r0, c0) - A).cwiseAbs().maxCoeff(), 0.0);
    const double row_sum = qp.C.middleRows<kContactRows>(r0).cwiseAbs().sum();
    EXPECT_NEAR(row_sum, A.cwiseAbs().sum(), 1e-12);  // nothing outside the hand's own Δλ
    // Row i holds lo - A λ <= A Δλ <= hi - A λ, i.e. the CWC on λ + Δλ.
    const ContactRowVector v = A * seiko.lambda(static_cast<Hand>(h));
    EXPECT_LT((qp.ub.segment<kContactRows>(r0) - (hi - v)).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_NEAR(qp.lb(r0), lo(0) - v(0), 1e-12);
  }
  const double dt = seiko.config().dt;
  for (int i = 0; i < 14; ++i) {
    const model::ArmModel& m = i < 7 ? sc.left : sc.right;
    const int j = i % 7;
    EXPECT_EQ(qp.C(i, i), 1.0);
    EXPECT_NEAR(qp.ub(i), std::max(std::min(m.q_max(j) - seiko.q()(i), m.dq_max(j) * dt), 0.0),
                1e-15);
    EXPECT_NEAR(qp.lb(i), std::min(std::max(m.q_min(j) - seiko.q()(i), -m.dq_max(j) * dt), 0.0),
                1e-15);
  }
  // The cost is a strictly convex quadratic.
  EXPECT_LT((qp.H - qp.H.transpose()).cwiseAbs().maxCoeff(), 1e-9);
  using MatrixH = Eigen::Matrix<double, kVars, kVars>;
  const double min_eig = Eigen::SelfAdjointEigenSolver<MatrixH>(qp.H).eigenvalues().minCoeff();
  EXPECT_GT(min_eig, 0.0);
}

TEST(SeikoMatrices, IterationsRemoveTheResiduals) {
  // From the perturbed state the equilibrium holds after one step (λ enters linearly, then the
  // projection) and the closure error (~1 cm, corrected at most 1 mm per step) vanishes in a few.
  Scene sc;
  Seiko seiko = perturbedGrasp(sc);
  const double closure0 = seiko.closureError().cwiseAbs().maxCoeff();
  ASSERT_GT(closure0, 5e-3);
  const SeikoOutput& o = seiko.step();
  ASSERT_TRUE(o.success) << qp::toString(o.qp_status);
  EXPECT_LT(o.equilibrium_residual, 1e-9);
  EXPECT_LT(o.closure_error, closure0);
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(seiko.step().success);
  EXPECT_LT(seiko.output().closure_error, 1e-8);
}

}  // namespace
}  // namespace bimanual::seiko
