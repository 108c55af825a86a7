// Fixed-size model of a serial chain of N revolute joints, in the spirit of Pinocchio's Model/Data
// split: ChainModel is built once at init (by the URDF loader) and is constant afterwards;
// ChainData is the per-call workspace; algorithms are free functions (algorithms.hpp).
//
// Frames: joint frame i is the URDF child-link frame of actuated joint i (the link it moves),
// with fixed joints collapsed into the following offsets. Everything the algorithms return is
// expressed in the world frame W unless the name says otherwise; the arm base sits at X_W_base.
#pragma once

#include <array>
#include <cstddef>
#include <string>

#include "bimanual/control/math/spatial.hpp"
#include "bimanual/hal/arm.hpp"

namespace bimanual::model {

// Maximum number of operational frames (flange, contact pad, ...) a chain carries.
inline constexpr int kMaxFrames = 16;

// Mass properties of one rigid body, in the body's joint frame.
struct BodyInertia {
  double mass = 0.0;                // kg
  Vector3 com = Vector3::Zero();    // m, centre of mass in the joint frame
  Matrix3 I_com = Matrix3::Zero();  // kg*m^2, rotational inertia about the CoM
};

// An operational frame rigidly attached to the body moved by joint `parent_joint`.
struct Frame {
  std::string name;       // URDF link name (or a configured tool frame name)
  int parent_joint = -1;  // index 0..N-1 of the joint whose body carries the frame
  SE3 X_joint_frame;      // pose of the frame in that joint frame
};

template <int N>
struct ChainModel {
  static constexpr int kDof = N;
  using VectorN = Eigen::Matrix<double, N, 1>;

  std::string source;     // file the model was loaded from (for messages)
  std::string base_link;  // URDF root link of the chain
  std::array<std::string, N> joint_names;

  SE3 X_W_base;                       // pose of the base link in the world frame
  std::array<SE3, N> X_parent_joint;  // joint i frame in joint i-1 frame (i=0: base) at q=0
  std::array<Vector3, N> axis;        // unit joint axis, in the joint frame
  std::array<BodyInertia, N> body;    // body moved by joint i, fixed children merged

  VectorN q_min, q_max;  // rad
  VectorN dq_max;        // rad/s
  VectorN tau_max;       // N*m

  Vector3 gravity_W{0.0, 0.0, -9.81};  // m/s^2, in the world frame

  std::array<Frame, kMaxFrames> frames;
  int num_frames = 0;

  // Index of the frame called `name`, or -1. Init-time helper (string compare).
  int frameIndex(const std::string& name) const {
    for (int i = 0; i < num_frames; ++i) {
      if (frames[static_cast<std::size_t>(i)].name == name) return i;
    }
    return -1;
  }
};

// Per-call workspace. Sized at compile time; never allocates.
template <int N>
struct ChainData {
  using VectorN = Eigen::Matrix<double, N, 1>;

  std::array<SE3, N> X_W_joint;   // joint frames in world (after forwardKinematics)
  std::array<Vector3, N> axis_W;  // joint axes in world
  // Workspace for recursive algorithms (spatial velocities, accelerations, forces, composite
  // inertias); the implementation owns the meaning of these.
  std::array<Vector6, N> v, a, f;
  std::array<Matrix6, N> Ic;
  Eigen::Matrix<double, 6, N> J_scratch;
  VectorN tau_scratch;

  // Joint i frame in joint i-1 frame (i=0: base) at the current q (after forwardKinematics).
  std::array<SE3, N> X_parent_joint_q;
  // World-frame quantities of the subtree rooted at body i (bodies i..N-1), after
  // forwardKinematics + the gravity/mass-matrix passes: total mass, first mass moment
  // sum(m_j c_j) and rotational inertia about the world origin.
  std::array<double, N> subtree_mass{};
  std::array<Vector3, N> subtree_moment;
  std::array<Matrix3, N> subtree_inertia_O;
  // Body-frame Newton-Euler workspace (RNEA): force and moment (about the joint-frame origin,
  // joint-frame axes) that the parent exerts on body i.
  std::array<Vector3, N> force, moment;
};

// One Panda arm: hal::kArmJoints joints.
using ArmModel = ChainModel<hal::kArmJoints>;
using ArmData = ChainData<hal::kArmJoints>;

}  // namespace bimanual::model
