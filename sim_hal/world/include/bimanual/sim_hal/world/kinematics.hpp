// Small forward-kinematics and inverse-kinematics helpers over a ChainModel for the simulation's
// own use (building bodies, placing arms, test set-ups). Independent of the controller's
// algorithms on purpose: the sim is the oracle the controller's model is checked against.
#pragma once

#include <array>

#include "bimanual/control/model/model.hpp"
#include "bimanual/hal/arm.hpp"

namespace bimanual::sim {

using JointFrames = std::array<SE3, hal::kArmJoints>;

// X_W_joint_i for all joints at q (the chain's own X_W_base included).
void chainForwardKinematics(const model::ArmModel& m, const hal::JointVector& q, JointFrames& X);

// Pose in W of operational frame `frame` given the joint frames.
SE3 chainFramePose(const model::ArmModel& m, const JointFrames& X, int frame);

// World-aligned geometric Jacobian [omega; v] of point `p_W` rigidly attached to joint `joint`'s
// body (columns of later joints are zero).
Eigen::Matrix<double, 6, hal::kArmJoints> chainPointJacobian(const model::ArmModel& m,
                                                             const JointFrames& X, int joint,
                                                             const Vector3& p_W);

// Damped least-squares IK for the pose of `frame` (init-time; iteration-capped). Starts at q0,
// stays inside the joint limits. Returns the residual (position m + rotation rad).
double solveFramePoseIk(const model::ArmModel& m, int frame, const SE3& X_W_target,
                        const hal::JointVector& q0, hal::JointVector& q, int max_iterations = 500);

}  // namespace bimanual::sim
