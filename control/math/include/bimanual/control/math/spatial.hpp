// Rigid transforms and the small SO(3)/SE(3) helpers every part of the controller shares.
//
// Conventions (used project-wide):
//  - X_A_B is the pose of frame B expressed in frame A: p_A = X_A_B * p_B.
//  - Spatial vectors are ordered [angular(3); linear(3)] (Featherstone): twists [omega; v],
//    wrenches [torque; force] (the order of the paper's lambda and of the authors' code).
//  - Units SI: m, rad, N, N*m, s.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace bimanual {

using Vector3 = Eigen::Vector3d;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix3 = Eigen::Matrix3d;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

// A rigid transform with an explicit rotation matrix and translation. Composition and inverse
// are closed-form, which keeps the hot loops free of Eigen::Transform's 4x4 products.
struct SE3 {
  Matrix3 R = Matrix3::Identity();
  Vector3 p = Vector3::Zero();

  static SE3 Identity() { return SE3{}; }
  SE3 operator*(const SE3& other) const { return SE3{R * other.R, R * other.p + p}; }
  Vector3 operator*(const Vector3& point) const { return R * point + p; }
  SE3 inverse() const { return SE3{R.transpose(), -(R.transpose() * p)}; }
  bool isApprox(const SE3& other, double tol = 1e-12) const {
    return R.isApprox(other.R, tol) && p.isApprox(other.p, tol);
  }
};

// Skew-symmetric matrix S(v) such that S(v) * w = v x w.
inline Matrix3 skew(const Vector3& v) {
  Matrix3 S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

// Rotation from URDF roll-pitch-yaw (fixed axes X, then Y, then Z): R = Rz(yaw) Ry(pitch) Rx(roll).
inline Matrix3 rotationFromRpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Vector3::UnitZ()) * Eigen::AngleAxisd(pitch, Vector3::UnitY()) *
          Eigen::AngleAxisd(roll, Vector3::UnitX()))
      .toRotationMatrix();
}

}  // namespace bimanual
