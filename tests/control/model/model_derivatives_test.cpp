// Analytical derivatives against central finite differences: d tau_s / dq (lambda fixed in the
// frame) and d (R_W_F^T v_W) / dq, on random q and lambda, for the Panda and a random arm.
#include <gtest/gtest.h>

#include <random>

#include "bimanual/control/model/algorithms.hpp"
#include "bimanual/control/urdf/urdf_loader.hpp"
#include "panda.hpp"
#include "random_urdf.hpp"

namespace bimanual {
namespace {

using model::ArmData;
using model::ArmModel;
using Vector7 = Eigen::Matrix<double, 7, 1>;
constexpr double kStep = 1e-6;
constexpr double kTol = 1e-6;

ArmModel load(const std::string& xml, const SE3& X_W_base) {
  urdf::ChainSpec spec;
  spec.X_W_base = X_W_base;
  spec.gravity_W = Vector3(0.3, -0.2, -9.81);
  return urdf::loadArmFromString(xml, "arm.urdf", spec);
}

double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

void checkDerivatives(const ArmModel& m, unsigned seed, int trials) {
  std::mt19937 rng(seed);
  ArmData d;
  double worst_tau = 0.0, worst_rot = 0.0, worst_def = 0.0;
  for (int n = 0; n < trials; ++n) {
    Vector7 q;
    for (int i = 0; i < 7; ++i) q[i] = uniform(rng, m.q_min[i], m.q_max[i]);
    Vector6 lambda;
    for (int i = 0; i < 3; ++i) lambda[i] = uniform(rng, -5, 5);
    for (int i = 3; i < 6; ++i) lambda[i] = uniform(rng, -50, 50);
    const Vector3 v_W(uniform(rng, -20, 20), uniform(rng, -20, 20), uniform(rng, -20, 20));
    for (int f = 0; f < m.num_frames; ++f) {
      model::MatrixNN<7> D;
      model::staticTorqueDerivative(m, d, q, f, lambda, D);
      model::forwardKinematics(m, d, q);
      model::Matrix3N<7> Dr;
      model::rotatedVectorDerivative(m, d, f, v_W, Dr);

      // tau_s itself is G - J_local^T lambda.
      Vector7 tau_s, G;
      model::staticTorque(m, d, q, f, lambda, tau_s);
      model::gravity(m, d, q, G);
      model::Matrix6N<7> Jl;
      model::frameJacobianLocal(m, d, f, Jl);
      worst_def =
          std::max(worst_def, (tau_s - (G - Jl.transpose() * lambda)).cwiseAbs().maxCoeff());

      for (int k = 0; k < 7; ++k) {
        Vector7 qp = q, qm = q;
        qp[k] += kStep;
        qm[k] -= kStep;
        Vector7 tp, tm;
        model::staticTorque(m, d, qp, f, lambda, tp);
        model::staticTorque(m, d, qm, f, lambda, tm);
        const Vector7 fd = (tp - tm) / (2 * kStep);
        worst_tau = std::max(worst_tau, (D.col(k) - fd).cwiseAbs().maxCoeff());

        model::forwardKinematics(m, d, qp);
        const Vector3 yp = model::framePose(m, d, f).R.transpose() * v_W;
        model::forwardKinematics(m, d, qm);
        const Vector3 ym = model::framePose(m, d, f).R.transpose() * v_W;
        worst_rot =
            std::max(worst_rot, (Dr.col(k) - (yp - ym) / (2 * kStep)).cwiseAbs().maxCoeff());
      }
    }
  }
  EXPECT_LT(worst_def, 1e-12);
  EXPECT_LT(worst_tau, kTol);
  EXPECT_LT(worst_rot, kTol);
  std::printf("worst |analytic - fd|: dtau_s/dq %.2e, d(R^T v)/dq %.2e; tau_s def %.2e\n",
              worst_tau, worst_rot, worst_def);
}

TEST(ModelDerivatives, PandaAllFrames) {
  SE3 X;
  X.R = rotationFromRpy(0.2, 0.4, -1.0);
  X.p = Vector3(0.1, 0.5, 0.3);
  checkDerivatives(load(test::pandaXml(), X), 21, 200);
}

TEST(ModelDerivatives, RandomArmsAllFrames) {
  for (unsigned seed = 30; seed < 33; ++seed) {
    SCOPED_TRACE(seed);
    checkDerivatives(load(test::RandomUrdf(seed).make(), SE3::Identity()), seed, 100);
  }
}

TEST(ModelDerivatives, RotatedVectorDerivativeMatchesHint) {
  // d(R^T v)/dq = S(R^T v) (R^T J_omega), J_omega the world angular Jacobian.
  const ArmModel m = load(test::pandaXml(), SE3::Identity());
  ArmData d;
  Vector7 q;
  q << 0.1, -0.5, 0.3, -2.0, 0.4, 1.6, -0.7;
  model::forwardKinematics(m, d, q);
  const int f = m.frameIndex("panda_pad_contact");
  const Vector3 v(1.0, -2.0, 3.0);
  model::Matrix3N<7> Dr;
  model::rotatedVectorDerivative(m, d, f, v, Dr);
  model::Matrix6N<7> Jw;
  model::frameJacobianWorld(m, d, f, Jw);
  const Matrix3 Rt = model::framePose(m, d, f).R.transpose();
  const model::Matrix3N<7> hint = skew(Rt * v) * (Rt * Jw.topRows<3>());
  EXPECT_LT((Dr - hint).cwiseAbs().maxCoeff(), 1e-13);
}

}  // namespace
}  // namespace bimanual
