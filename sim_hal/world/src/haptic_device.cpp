#include "bimanual/sim_hal/world/haptic_device.hpp"

#include <Eigen/Geometry>
#include <algorithm>

#include "bimanual/control/math/lie.hpp"

namespace bimanual::sim {
void HapticDeviceSim::step(double dt, const HandSample& hand) noexcept {
  const HapticSimConfig& c = cfg_;
  buttons_ = hand.buttons;
  const bool force_on = mode_ == hal::HapticMode::kForce;
  const bool brake = mode_ == hal::HapticMode::kBrake;

  // Translation: hand spring + rendered force + workspace wall + device damping (+ brake).
  hand_force_ = c.hand_stiffness * (hand.pose.position - s_.x) +
                c.hand_damping * (hand.linear_velocity - s_.v);
  Eigen::Vector3d f = hand_force_ - c.damping * s_.v;
  if (force_on) f += cmd_.force;
  if (brake) f -= c.brake_damping * s_.v;
  const double r = s_.x.norm();
  if (r > c.limits.workspace_radius) {
    const Eigen::Vector3d n = s_.x / r;
    f -= c.wall_stiffness * (r - c.limits.workspace_radius) * n;
    f -= 2.0 * std::sqrt(c.wall_stiffness * c.mass) * std::max(0.0, n.dot(s_.v)) * n;
  }
  s_.v += dt * f / c.mass;
  s_.x += dt * s_.v;

  // Wrist: hand rotational spring + rendered torque (body treated as a sphere of `inertia`).
  Eigen::Vector3d t =
      c.hand_rot_stiffness * lie::so3Log(hand.pose.rotation * s_.R.transpose()) +
      c.hand_rot_damping * (hand.angular_velocity - s_.w) - c.angular_damping * s_.w;
  if (force_on) t += cmd_.torque;
  if (brake) t -= 0.05 * s_.w;
  s_.w += dt * t / c.inertia;
  s_.R = lie::so3Exp(s_.w * dt) * s_.R;
  // Re-orthonormalize to keep R a rotation over long runs.
  s_.R = Eigen::Quaterniond(s_.R).normalized().toRotationMatrix();

  // Gripper: hand fingers as a spring on the angle, the gripper force acting on a lever.
  double tg = c.hand_grip_stiffness * (hand.pose.gripper - s_.g) +
              c.hand_grip_damping * (hand.gripper_rate - s_.gdot) - c.gripper_damping * s_.gdot;
  if (force_on) tg += c.gripper_radius * cmd_.gripper_force;
  s_.gdot += dt * tg / c.gripper_inertia;
  s_.g += dt * s_.gdot;
  if (s_.g < 0.0) {
    s_.g = 0.0;
    s_.gdot = std::max(0.0, s_.gdot);
  } else if (s_.g > c.limits.gripper_max_angle) {
    s_.g = c.limits.gripper_max_angle;
    s_.gdot = std::min(0.0, s_.gdot);
  }
}

}  // namespace bimanual::sim
