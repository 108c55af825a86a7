#include "bimanual/sim_hal/world/kinematics.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "bimanual/control/math/lie.hpp"

namespace bimanual::sim {

void chainForwardKinematics(const model::ArmModel& m, const hal::JointVector& q, JointFrames& X) {
  SE3 parent = m.X_W_base;
  for (int i = 0; i < hal::kArmJoints; ++i) {
    const auto k = static_cast<std::size_t>(i);
    SE3 joint{Eigen::AngleAxisd(q(i), m.axis[k]).toRotationMatrix(), Vector3::Zero()};
    X[k] = parent * m.X_parent_joint[k] * joint;
    parent = X[k];
  }
}

SE3 chainFramePose(const model::ArmModel& m, const JointFrames& X, int frame) {
  const auto& f = m.frames[static_cast<std::size_t>(frame)];
  return X[static_cast<std::size_t>(f.parent_joint)] * f.X_joint_frame;
}

Eigen::Matrix<double, 6, hal::kArmJoints> chainPointJacobian(const model::ArmModel& m,
                                                             const JointFrames& X, int joint,
                                                             const Vector3& p_W) {
  Eigen::Matrix<double, 6, hal::kArmJoints> J = Eigen::Matrix<double, 6, hal::kArmJoints>::Zero();
  for (int j = 0; j <= joint; ++j) {
    const auto k = static_cast<std::size_t>(j);
    const Vector3 a = X[k].R * m.axis[k];
    J.block<3, 1>(0, j) = a;
    J.block<3, 1>(3, j) = a.cross(p_W - X[k].p);
  }
  return J;
}

double solveFramePoseIk(const model::ArmModel& m, int frame, const SE3& X_W_target,
                        const hal::JointVector& q0, hal::JointVector& q, int max_iterations) {
  q = q0;
  JointFrames X;
  double residual = 1e9;
  const int parent = m.frames[static_cast<std::size_t>(frame)].parent_joint;
  for (int it = 0; it < max_iterations; ++it) {
    chainForwardKinematics(m, q, X);
    const SE3 F = chainFramePose(m, X, frame);
    Vector6 e;
    e.head<3>() = lie::so3Log(X_W_target.R * F.R.transpose());
    e.tail<3>() = X_W_target.p - F.p;
    residual = e.head<3>().norm() + e.tail<3>().norm();
    if (residual < 1e-10) break;
    const auto J = chainPointJacobian(m, X, parent, F.p);
    const double lambda2 = 1e-4;
    const Eigen::Matrix<double, 6, 6> A =
        J * J.transpose() + lambda2 * Eigen::Matrix<double, 6, 6>::Identity();
    hal::JointVector dq = J.transpose() * A.ldlt().solve(e);
    // Pull gently towards mid-range in the null space to stay away from limits.
    const hal::JointVector mid = 0.5 * (m.q_min + m.q_max);
    const Eigen::Matrix<double, hal::kArmJoints, hal::kArmJoints> N =
        Eigen::Matrix<double, hal::kArmJoints, hal::kArmJoints>::Identity() -
        J.transpose() * A.ldlt().solve(J);
    dq += N * (0.05 * (mid - q));
    q = (q + dq).cwiseMax(m.q_min).cwiseMin(m.q_max);
  }
  return residual;
}

}  // namespace bimanual::sim
