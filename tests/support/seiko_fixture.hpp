// Shared set-up of the SEIKO tests and benchmark, in the world's convention (model::BimanualLayout,
// the simulation and bimanual_fw): two Panda arms, the left base at W, the right one 0.6 m along
// -y; a box between them grasped by firmware::graspConfiguration, the one grasp IK of the project
// (left pad on the box's +y face, right pad on its -y face, pads' z into the box, x along W x).
// Tests including it link bimanual_control_seiko, bimanual_control_urdf and bimanual_firmware_run.
#pragma once

#include <stdexcept>
#include <string>

#include "bimanual/control/model/bimanual_system.hpp"
#include "bimanual/control/seiko/seiko.hpp"
#include "bimanual/firmware/run/sim_backend.hpp"
#include "panda.hpp"

namespace bimanual::seiko::test {

inline constexpr double kBoxWidth = 0.25;  // m, distance between the pad surfaces
inline constexpr double kMidY = -0.3;      // m, W y midway between the two bases

// A set-up step that must succeed: throws the refusal's reason (the test then fails naming it).
inline void require(Status status) {
  if (!status.ok()) throw std::runtime_error(std::string("SEIKO refused: ") + status.reason());
}

struct Scene {
  model::BimanualLayout layout;
  model::ArmModel left = bimanual::test::loadPanda(layout.X_W_base_left);
  model::ArmModel right = bimanual::test::loadPanda(layout.X_W_base_right);
};

// Brings `seiko` (built on `scene`'s arms) to a converged bimanual grasp of a box of width
// kBoxWidth centred at `centre`: the arms at graspConfiguration's joint angles, then the grasp
// (CoM at p_L_com, in the left hand frame: x along W x, y along W z, z along W -y) and a converged
// wrench distribution with the object target at the current object pose. Returns false if the
// hands are not within 0.1 mm of the grasp poses.
inline bool graspBox(const Scene& scene, Seiko& seiko, const Vector3& centre,
                     const Vector3& p_L_com, double squeeze = 80.0) {
  hal::JointVector q_L, q_R;
  try {
    firmware::graspConfiguration(scene.left, scene.right, "panda_pad_contact", centre, kBoxWidth,
                                 q_L, q_R);
  } catch (const std::runtime_error&) {
    return false;
  }
  Vector14 q;
  q << q_L, q_R;
  Vector6 lambda = Vector6::Zero();
  lambda(5) = squeeze;  // along the pad's z, into the box
  if (!seiko.setState(q, lambda, lambda).ok()) return false;
  const bool reached =
      (seiko.handPose(kLeft).p - firmware::leftGraspPose(centre, kBoxWidth).p).norm() < 1e-4 &&
      (seiko.handPose(kRight).p - firmware::rightGraspPose(centre, kBoxWidth).p).norm() < 1e-4;
  require(seiko.setPostureTarget(seiko.q()));
  require(seiko.setGraspFromState(p_L_com));
  seiko.setMode(Mode::kBimanual);
  require(seiko.setObjectTarget(seiko.objectPose()));
  for (int i = 0; i < 3000; ++i) seiko.step();
  require(seiko.setObjectTarget(seiko.objectPose()));
  return reached;
}

// A SEIKO built with `config` holding the box at the shipped grasp: centred at (0.45, kMidY, 0.35),
// its CoM at the box's centre. Throws if the grasp is not reached.
inline Seiko heldBox(const Scene& scene, const SeikoConfig& config) {
  Seiko s(scene.left, scene.right, config);
  if (!graspBox(scene, s, Vector3(0.45, kMidY, 0.35), Vector3(0.0, 0.0, 0.5 * kBoxWidth))) {
    throw std::runtime_error("the grasp was not reached");
  }
  return s;
}

inline ObjectModel box(double mass) {
  ObjectModel o;
  o.mass = mass;
  return o;
}

}  // namespace bimanual::seiko::test
