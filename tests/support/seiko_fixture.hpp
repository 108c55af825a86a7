// Shared setup of the SEIKO tests and benchmark: two Panda arms (left base at the world origin,
// right base 0.6 m along +y), pads facing each other across a box in front of the robots.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include "bimanual/control/seiko/seiko.hpp"
#include "bimanual/control/urdf/urdf_loader.hpp"
#include "test_paths.hpp"

namespace bimanual::seiko::test {

inline constexpr double kBaseOffsetY = 0.6;  // m, right arm base along +y
inline constexpr double kBoxWidth = 0.25;    // m, distance between the pad surfaces

inline model::ArmModel loadArm(double base_y) {
  urdf::ChainSpec spec;
  spec.urdf_path = bimanual::test::pandaUrdf();
  spec.tip_link = "panda_pad_contact";
  spec.X_W_base.p = Vector3(0.0, base_y, 0.0);
  return urdf::loadArm(spec);
}

// A set-up step that must succeed: throws the refusal's reason (the test then fails naming it).
inline void require(Status status) {
  if (!status.ok()) throw std::runtime_error(std::string("SEIKO refused: ") + status.reason());
}

// Hand targets with the box centre at `centre`: left pad z along +y, right pad z along -y, both x
// along world +x.
inline SE3 leftHandAt(const Vector3& centre) {
  SE3 X;
  X.R.col(0) = Vector3::UnitX();
  X.R.col(2) = Vector3::UnitY();
  X.R.col(1) = X.R.col(2).cross(X.R.col(0));
  X.p = centre - Vector3(0.0, 0.5 * kBoxWidth, 0.0);
  return X;
}
inline SE3 rightHandAt(const Vector3& centre) {
  SE3 X;
  X.R.col(0) = Vector3::UnitX();
  X.R.col(2) = -Vector3::UnitY();
  X.R.col(1) = X.R.col(2).cross(X.R.col(0));
  X.p = centre + Vector3(0.0, 0.5 * kBoxWidth, 0.0);
  return X;
}

inline Vector14 initialGuess() {
  Vector14 q;
  q << 0.3, -0.2, 0.0, -2.0, 1.5, 1.6, 0.0, -0.3, -0.2, 0.0, -2.0, -1.5, 1.6, 0.0;
  return q;
}

struct Scene {
  model::ArmModel left = loadArm(0.0);
  model::ArmModel right = loadArm(kBaseOffsetY);
};

// Brings `seiko` to a converged bimanual grasp: IK (independent mode, zero wrenches) to the hand
// poses around `centre`, then the grasp (CoM at p_L_com) and a converged wrench distribution with
// the object target at the current object pose. Returns false if the IK did not converge.
inline bool graspBox(Seiko& seiko, const Vector3& centre, const Vector3& p_L_com,
                     double squeeze = 80.0) {
  SeikoConfig ik = seiko.config();
  const SeikoConfig nominal = ik;
  ik.dt = 0.01;  // larger steps while placing the arms
  ik.weights.posture = 0.0;  // posture and torque terms would pull the hands off the targets
  ik.torque_cost = false;
  require(seiko.setConfig(ik));
  seiko.setMode(Mode::kIndependent);
  require(seiko.setState(initialGuess(), Vector6::Zero(), Vector6::Zero()));
  require(seiko.setPostureTarget(initialGuess()));
  require(seiko.setHandTarget(kLeft, leftHandAt(centre)));
  require(seiko.setHandTarget(kRight, rightHandAt(centre)));
  for (int i = 0; i < 4000; ++i) seiko.step();
  const bool reached = (seiko.handPose(kLeft).p - leftHandAt(centre).p).norm() < 1e-4 &&
                       (seiko.handPose(kRight).p - rightHandAt(centre).p).norm() < 1e-4;
  require(seiko.setConfig(nominal));
  require(seiko.setPostureTarget(seiko.q()));
  Vector6 lambda = Vector6::Zero();
  lambda(5) = squeeze;
  require(seiko.setState(seiko.q(), lambda, lambda));
  require(seiko.setGraspFromState(p_L_com));
  seiko.setMode(Mode::kBimanual);
  require(seiko.setObjectTarget(seiko.objectPose()));
  for (int i = 0; i < 3000; ++i) seiko.step();
  require(seiko.setObjectTarget(seiko.objectPose()));
  return reached;
}

inline ObjectModel box(double mass) {
  ObjectModel o;
  o.mass = mass;
  return o;
}

}  // namespace bimanual::seiko::test
