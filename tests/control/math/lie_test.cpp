// SO(3)/SE(3) helpers (lie.hpp): log/exp round trips near 0 and near pi, pose error, relative
// twist against finite differences, wrench transform against power invariance.
#include "bimanual/control/math/lie.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace bimanual {
namespace {

constexpr double kPi = std::numbers::pi;

Vector3 randomUnit(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vector3 v(n(rng), n(rng), n(rng));
  return v.normalized();
}

SE3 randomPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return SE3{lie::so3Exp(randomUnit(rng) * 3.0 * std::abs(u(rng))),
             Vector3(u(rng), u(rng), u(rng))};
}

TEST(Lie, ExpMatchesEigenAngleAxis) {
  std::mt19937 rng(1);
  for (int i = 0; i < 200; ++i) {
    const Vector3 axis = randomUnit(rng);
    const double angle = kPi * (i + 0.5) / 200.0;
    const Matrix3 R_ref = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    EXPECT_TRUE(lie::so3Exp(angle * axis).isApprox(R_ref, 1e-13));
  }
}

TEST(Lie, LogInvertsExpOverTheWholeRange) {
  std::mt19937 rng(2);
  for (int i = 0; i < 2000; ++i) {
    const Vector3 w = randomUnit(rng) * (kPi * (i + 0.5) / 2000.0);
    const Vector3 w_back = lie::so3Log(lie::so3Exp(w));
    EXPECT_LT((w_back - w).norm(), 1e-12) << "angle " << w.norm();
  }
}

TEST(Lie, LogNearZero) {
  std::mt19937 rng(3);
  for (double angle : {0.0, 1e-15, 1e-12, 1e-9, 1e-6, 9.99e-5, 1e-4, 1.01e-4, 1e-3}) {
    const Vector3 w = randomUnit(rng) * angle;
    const Vector3 w_back = lie::so3Log(lie::so3Exp(w));
    EXPECT_LT((w_back - w).norm(), 1e-15 + 1e-12 * angle) << "angle " << angle;
    EXPECT_TRUE(w_back.allFinite());
  }
}

TEST(Lie, LogNearPi) {
  std::mt19937 rng(4);
  for (double eps : {1e-3, 1e-5, 1e-7, 1e-9, 1e-11, 0.1416, 0.1415}) {
    for (int k = 0; k < 20; ++k) {
      const Vector3 axis = randomUnit(rng);
      const Vector3 w = axis * (kPi - eps);
      const Matrix3 R = Eigen::AngleAxisd(kPi - eps, axis).toRotationMatrix();
      const Vector3 w_back = lie::so3Log(R);
      EXPECT_LT((w_back - w).norm(), 1e-9) << "pi - " << eps;
      EXPECT_NEAR(lie::so3Angle(R), kPi - eps, 1e-12);
      EXPECT_TRUE(lie::so3Exp(w_back).isApprox(R, 1e-12));
    }
  }
}

TEST(Lie, LogExactlyPiGivesAValidRotationVector) {
  for (const Vector3& axis :
       {Vector3(Vector3::UnitX()), Vector3(Vector3::UnitY()), Vector3(Vector3::UnitZ()),
        Vector3(Vector3(1, 1, 0).normalized()), Vector3(Vector3(1, -2, 3).normalized())}) {
    const Matrix3 R = Eigen::AngleAxisd(kPi, axis).toRotationMatrix();
    const Vector3 w = lie::so3Log(R);
    EXPECT_NEAR(w.norm(), kPi, 1e-12);
    EXPECT_NEAR(std::abs(w.normalized().dot(axis)), 1.0, 1e-12);  // +-axis: both are logs of R
    EXPECT_TRUE(lie::so3Exp(w).isApprox(R, 1e-12));
  }
}

TEST(Lie, LogOfSlightlyNonOrthogonalMatrixStaysFinite) {
  Matrix3 R = Eigen::AngleAxisd(kPi, Vector3::UnitZ()).toRotationMatrix();
  R(0, 0) -= 1e-9;  // trace below -1: cos clamps
  EXPECT_TRUE(lie::so3Log(R).allFinite());
  Matrix3 I = Matrix3::Identity();
  I(0, 0) += 1e-9;  // trace above 3
  EXPECT_TRUE(lie::so3Log(I).allFinite());
}

// Eigen's angle-axis conversions, an oracle nobody here wrote, give the same maps to rounding.
TEST(Lie, MapsAgreeWithEigensAngleAxis) {
  std::mt19937 rng(7);
  for (int i = 0; i < 2000; ++i) {
    const Vector3 w = randomUnit(rng) * (kPi * (i + 0.5) / 2000.0);
    const Eigen::AngleAxisd aa_w(w.norm(), w.normalized());
    EXPECT_TRUE(aa_w.toRotationMatrix().isApprox(lie::so3Exp(w), 1e-13));
    const Matrix3 R = lie::so3Exp(w);
    const Eigen::AngleAxisd aa_R(R);
    EXPECT_LT((aa_R.angle() * aa_R.axis() - lie::so3Log(R)).norm(), 1e-11) << "angle " << w.norm();
  }
}

TEST(Lie, IsRotationAcceptsRotationsOnly) {
  EXPECT_TRUE(lie::isRotation(lie::so3Exp(Vector3(0.3, -1.0, 2.0))));
  EXPECT_FALSE(lie::isRotation(-Matrix3::Identity()));         // a reflection
  EXPECT_FALSE(lie::isRotation(1.001 * Matrix3::Identity()));  // not orthonormal
  Matrix3 nan = Matrix3::Identity();
  nan(1, 2) = std::nan("");
  EXPECT_FALSE(lie::isRotation(nan));
}

TEST(Lie, Se3ExpLogRoundTrip) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 500; ++i) {
    Vector6 xi;
    xi.head<3>() = randomUnit(rng) * (kPi - 1e-6) * std::abs(u(rng));
    xi.tail<3>() = Vector3(u(rng), u(rng), u(rng));
    if (i == 0) xi.head<3>().setZero();
    if (i == 1) xi.head<3>() *= 1e-7 / xi.head<3>().norm();
    const Vector6 back = lie::se3Log(lie::se3Exp(xi));
    EXPECT_LT((back - xi).norm(), 1e-9) << i;
  }
  // Against an independent integration of the constant body screw in 4096 second-order steps.
  Vector6 xi;
  xi << 0.3, -0.7, 1.1, 0.5, -0.2, 0.9;
  const Vector3 w_n = xi.head<3>() / 4096.0, v_n = xi.tail<3>() / 4096.0;
  SE3 step{lie::so3Exp(w_n), v_n + 0.5 * w_n.cross(v_n)};  // second-order step
  SE3 X;
  for (int i = 0; i < 4096; ++i) X = X * step;  // body-frame screw integrated in 4096 steps
  const SE3 X_exp = lie::se3Exp(xi);
  EXPECT_TRUE(X_exp.R.isApprox(X.R, 1e-12));
  EXPECT_LT((X_exp.p - X.p).norm(), 1e-6);
}

TEST(Lie, PoseErrorAndIncrementAreInverse) {
  std::mt19937 rng(6);
  for (int i = 0; i < 500; ++i) {
    const SE3 X_d = randomPose(rng), X = randomPose(rng);
    const Vector6 e = lie::poseError(X_d, X);
    EXPECT_TRUE(lie::applyIncrement(X, e).isApprox(X_d, 1e-10));
    EXPECT_LE(e.head<3>().norm(), kPi + 1e-12);
  }
  const SE3 X = randomPose(rng);
  EXPECT_LT(lie::poseError(X, X).norm(), 1e-15);
}

TEST(Lie, PoseErrorNearPiIsTheShortRotation) {
  const SE3 X;  // identity
  for (double eps : {1e-3, 1e-8}) {
    const SE3 X_d{Eigen::AngleAxisd(kPi - eps, Vector3::UnitY()).toRotationMatrix(),
                  Vector3::Zero()};
    const Vector6 e = lie::poseError(X_d, X);
    EXPECT_NEAR(e[1], kPi - eps, 1e-9);
    EXPECT_NEAR(e[0], 0.0, 1e-9);
    EXPECT_NEAR(e[2], 0.0, 1e-9);
    // Just past pi the short way round flips: the error is the rotation by -(pi - eps).
    const SE3 X_d2{Eigen::AngleAxisd(kPi + eps, Vector3::UnitY()).toRotationMatrix(),
                   Vector3::Zero()};
    EXPECT_NEAR(lie::poseError(X_d2, X)[1], -(kPi - eps), 1e-9);
  }
}

TEST(Lie, PoseErrorRateIsMinusTheTwist) {
  // For a fixed desired pose, d e / dt = -[omega; v] at e = 0 (world-aligned twist).
  std::mt19937 rng(7);
  const SE3 X = randomPose(rng);
  Vector6 nu;
  nu << 0.2, -0.4, 0.3, 0.1, 0.5, -0.2;
  const double h = 1e-7;
  const SE3 X_next = lie::applyIncrement(X, nu * h);
  const Vector6 rate = (lie::poseError(X, X_next) - lie::poseError(X, X)) / h;
  EXPECT_LT((rate + nu).norm(), 1e-6);
}

TEST(Lie, RelativeTwistMatchesFiniteDifference) {
  std::mt19937 rng(8);
  for (int i = 0; i < 50; ++i) {
    const SE3 X_W_L = randomPose(rng), X_W_R = randomPose(rng);
    Vector6 nu_L, nu_R;
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int k = 0; k < 6; ++k) {
      nu_L[k] = u(rng);
      nu_R[k] = u(rng);
    }
    const double h = 1e-6;
    // Central difference of X_L_R along the world-aligned twists.
    const SE3 Lp = lie::applyIncrement(X_W_L, nu_L * h), Lm = lie::applyIncrement(X_W_L, -nu_L * h);
    const SE3 Rp = lie::applyIncrement(X_W_R, nu_R * h), Rm = lie::applyIncrement(X_W_R, -nu_R * h);
    const SE3 rel_p = lie::relativePose(Lp, Rp), rel_m = lie::relativePose(Lm, Rm);
    const Vector6 fd = lie::poseError(rel_p, rel_m) / (2.0 * h);
    const Vector6 nu_rel = lie::relativeTwist(X_W_L, nu_L, X_W_R, nu_R);
    EXPECT_LT((fd - nu_rel).norm(), 1e-6) << i;
  }
}

TEST(Lie, WrenchTransformPreservesPower) {
  std::mt19937 rng(9);
  for (int i = 0; i < 50; ++i) {
    const SE3 X_A_B = randomPose(rng);
    // Motion transform ^A X_B: [w_A; v_A] = [R w_B; R v_B + p x R w_B].
    Matrix6 Xm = Matrix6::Zero();
    Xm.topLeftCorner<3, 3>() = X_A_B.R;
    Xm.bottomLeftCorner<3, 3>() = skew(X_A_B.p) * X_A_B.R;
    Xm.bottomRightCorner<3, 3>() = X_A_B.R;
    Vector6 twist_B = Vector6::Random(), wrench_B = Vector6::Random();
    const double p_B = twist_B.dot(wrench_B);
    const double p_A = (Xm * twist_B).dot(lie::wrenchTransform(X_A_B) * wrench_B);
    EXPECT_NEAR(p_A, p_B, 1e-12);
  }
  // A pure force at B's origin, seen from A: torque p x f.
  const SE3 X_A_B{Matrix3::Identity(), Vector3(1.0, 0.0, 0.0)};
  Vector6 w_B;
  w_B << 0, 0, 0, 0, 0, -10.0;
  const Vector6 w_A = lie::wrenchTransform(X_A_B) * w_B;
  EXPECT_NEAR(w_A[1], 10.0, 1e-12);  // (1,0,0) x (0,0,-10) = (0, 10, 0)
  EXPECT_NEAR(w_A[5], -10.0, 1e-12);
}

}  // namespace
}  // namespace bimanual
