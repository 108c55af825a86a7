// SO(3)/SE(3) maps and the pose/twist/wrench helpers the interaction controller, the admittance
// and the operator interface share. Header-only, allocation-free, no branches that can produce NaN.
//
// Conventions (spatial.hpp): spatial vectors [angular; linear]; X_A_B is the pose of B in A.
//  - "World-aligned" twist of a frame F: [omega_W; v_W(origin of F)] (Pinocchio's
//    LOCAL_WORLD_ALIGNED), the twist J_world * dq of control/model's algorithms.hpp.
//  - Pose error between a desired and a measured pose, both given in a common frame A, is
//    e = [log(R_A_d * R_A^T); p_A_d - p_A] in A's axes: the rotation vector that turns the measured
//    orientation onto the desired one (left/"spatial" error), and the position difference. Its rate
//    for a fixed desired pose is -[omega_A; v_A] to first order, so PD(e, twist) is a
//    spring-damper.
#pragma once

#include <algorithm>
#include <cmath>

#include "bimanual/control/math/spatial.hpp"

namespace bimanual::lie {

// vee of the skew-symmetric part: (R - R^T)/2 = S(w)  ->  w.
inline Vector3 veeOfAntisymmetric(const Matrix3& R) {
  return 0.5 * Vector3(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
}

// Exponential map of so(3) (Rodrigues), Taylor-expanded below 1e-4 rad.
inline Matrix3 so3Exp(const Vector3& w) {
  const double theta2 = w.squaredNorm();
  const double theta = std::sqrt(theta2);
  double a, b;  // R = I + a S(w) + b S(w)^2
  if (theta < 1e-4) {
    a = 1.0 - theta2 / 6.0;
    b = 0.5 - theta2 / 24.0;
  } else {
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta2;
  }
  const Matrix3 S = skew(w);
  return Matrix3::Identity() + a * S + b * S * S;
}

// Logarithm of SO(3): the rotation vector w, |w| in [0, pi], with so3Exp(w) = R.
// Robust in both singular regions:
//  - near 0 the ratio theta/sin(theta) is Taylor-expanded;
//  - near pi, sin(theta) -> 0 makes the antisymmetric part useless for the axis, so the axis comes
//    from the symmetric part (R + R^T)/2 - cos(theta) I = (1 - cos(theta)) a a^T (largest column),
//    with its sign taken from the antisymmetric part (the sign is irrelevant exactly at pi).
// The angle always comes from atan2(|sin|, cos), accurate over the whole range.
inline Vector3 so3Log(const Matrix3& R) {
  const Vector3 s = veeOfAntisymmetric(R);  // sin(theta) * axis
  const double sin_theta = s.norm();
  const double cos_theta = std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0);
  const double theta = std::atan2(sin_theta, cos_theta);
  if (theta < 1e-4) {
    return (1.0 + theta * theta / 6.0) * s;  // theta / sin(theta) ~ 1 + theta^2/6
  }
  if (theta < 3.0) {
    return (theta / sin_theta) * s;
  }
  // Near pi: axis from the symmetric part.
  const Matrix3 B = 0.5 * (R + R.transpose()) - cos_theta * Matrix3::Identity();
  int k = 0;
  B.diagonal().maxCoeff(&k);
  Vector3 axis = B.col(k);
  const double n = axis.norm();
  axis = n > 0.0 ? Vector3(axis / n) : Vector3::UnitX();
  if (axis.dot(s) < 0.0) axis = -axis;
  return theta * axis;
}

// Rotation angle of R in [0, pi].
inline double so3Angle(const Matrix3& R) {
  const double cos_theta = std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0);
  return std::atan2(veeOfAntisymmetric(R).norm(), cos_theta);
}

// True for a finite, orthonormal (to 1e-6), right-handed R: the check configurations and targets
// get before they are used.
inline bool isRotation(const Matrix3& R) {
  if (!R.allFinite()) return false;
  const double orth = (R.transpose() * R - Matrix3::Identity()).cwiseAbs().maxCoeff();
  return orth < 1e-6 && std::abs(R.determinant() - 1.0) < 1e-6;
}

// SO(3) left Jacobian V(w) (so that the translation of se3Exp is V(w) v) and its inverse.
inline Matrix3 so3LeftJacobian(const Vector3& w) {
  const double theta2 = w.squaredNorm();
  const double theta = std::sqrt(theta2);
  double b, c;  // V = I + b S + c S^2
  if (theta < 1e-4) {
    b = 0.5 - theta2 / 24.0;
    c = 1.0 / 6.0 - theta2 / 120.0;
  } else {
    b = (1.0 - std::cos(theta)) / theta2;
    c = (theta - std::sin(theta)) / (theta2 * theta);
  }
  const Matrix3 S = skew(w);
  return Matrix3::Identity() + b * S + c * S * S;
}

inline Matrix3 so3LeftJacobianInverse(const Vector3& w) {
  const double theta2 = w.squaredNorm();
  const double theta = std::sqrt(theta2);
  double c;  // V^-1 = I - S/2 + c S^2
  if (theta < 1e-4) {
    c = 1.0 / 12.0 + theta2 / 720.0;
  } else {
    // (1/theta^2) (1 - theta sin / (2 (1 - cos))); 1 - cos > 0 on (1e-4, pi].
    c = (1.0 - theta * std::sin(theta) / (2.0 * (1.0 - std::cos(theta)))) / theta2;
  }
  const Matrix3 S = skew(w);
  return Matrix3::Identity() - 0.5 * S + c * S * S;
}

// Exponential map of se(3) for xi = [w; v] (body-fixed screw, standard Lie-group convention).
inline SE3 se3Exp(const Vector6& xi) {
  const Vector3 w = xi.head<3>();
  return SE3{so3Exp(w), so3LeftJacobian(w) * xi.tail<3>()};
}

// Logarithm of SE(3): xi = [w; v] with se3Exp(xi) = X.
inline Vector6 se3Log(const SE3& X) {
  Vector6 xi;
  xi.head<3>() = so3Log(X.R);
  xi.tail<3>() = so3LeftJacobianInverse(xi.head<3>()) * X.p;
  return xi;
}

// Pose error e = [log(R_d R^T); p_d - p], both poses in the same frame A, result in A's axes.
inline Vector6 poseError(const SE3& X_A_desired, const SE3& X_A_measured) {
  Vector6 e;
  e.head<3>() = so3Log(X_A_desired.R * X_A_measured.R.transpose());
  e.tail<3>() = X_A_desired.p - X_A_measured.p;
  return e;
}

// Applies a pose increment expressed like poseError: R <- exp(dw) R, p <- p + dp (A's axes).
// poseError(applyIncrement(X, e), X) == e for |e_w| < pi.
inline SE3 applyIncrement(const SE3& X_A, const Vector6& e_A) {
  return SE3{so3Exp(e_A.head<3>()) * X_A.R, X_A.p + e_A.tail<3>()};
}

// Relative pose of R in L: X_L_R = X_W_L^-1 X_W_R.
inline SE3 relativePose(const SE3& X_W_L, const SE3& X_W_R) { return X_W_L.inverse() * X_W_R; }

// Rate of the relative pose X_L_R, from the world-aligned twists of both frames:
// [omega; v] in L's axes with d/dt R_L_R = S(omega) R_L_R and d/dt p_L_R = v.
//   omega = R_W_L^T (omega_R - omega_L)
//   v     = R_W_L^T (v_R - v_L - omega_L x (p_R - p_L))
inline Vector6 relativeTwist(const SE3& X_W_L, const Vector6& nu_W_L, const SE3& X_W_R,
                             const Vector6& nu_W_R) {
  const Matrix3 RT = X_W_L.R.transpose();
  Vector6 nu_L;
  nu_L.head<3>() = RT * (nu_W_R.head<3>() - nu_W_L.head<3>());
  nu_L.tail<3>() =
      RT * (nu_W_R.tail<3>() - nu_W_L.tail<3>() - nu_W_L.head<3>().cross(X_W_R.p - X_W_L.p));
  return nu_L;
}

// Wrench transformation ^A X_B^*: maps a wrench [torque; force] in B's axes about B's origin to
// the same wrench in A's axes about A's origin (Featherstone's X^*):
//   f_A = R f_B,   tau_A = R tau_B + p x (R f_B)   with (R, p) = X_A_B.
inline Matrix6 wrenchTransform(const SE3& X_A_B) {
  Matrix6 X = Matrix6::Zero();
  X.topLeftCorner<3, 3>() = X_A_B.R;
  X.topRightCorner<3, 3>() = skew(X_A_B.p) * X_A_B.R;
  X.bottomRightCorner<3, 3>() = X_A_B.R;
  return X;
}

// Rotates a spatial vector's two halves by R (change of axes without change of reference point).
inline Vector6 rotateSpatial(const Matrix3& R, const Vector6& s) {
  Vector6 out;
  out.head<3>() = R * s.head<3>();
  out.tail<3>() = R * s.tail<3>();
  return out;
}

}  // namespace bimanual::lie
