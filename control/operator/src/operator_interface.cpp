// Operator interface (eq. 6); see operator_interface.hpp.
#include "bimanual/control/operator/operator_interface.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace bimanual::op {

Vector6 DeviceCommand::displacementW(const DeviceInput& in) const {
  const Vector6 d = lie::poseError(in.X_base_dev, mapping_.X_base_nominal);  // dev (-) nominal
  return lie::rotateSpatial(mapping_.R_W_base, d);
}

void DeviceCommand::init(const DeviceMapping& mapping, const SE3& X_W_target,
                         const DeviceInput& now) {
  mapping_ = mapping;
  reanchor(X_W_target, now);
}

void DeviceCommand::reanchor(const SE3& X_W_target, const DeviceInput& now) {
  // Choose X_ref so that the pose-mode parts map the current displacement onto the target.
  const Vector6 d = displacementW(now);
  target_ = X_W_target;
  ref_ = X_W_target;
  if (mapping_.rotation == CommandMode::kPose) {
    ref_.R = lie::so3Exp(-mapping_.scale_angular * d.head<3>()) * X_W_target.R;
  }
  if (mapping_.translation == CommandMode::kPose) {
    ref_.p = X_W_target.p - mapping_.scale_linear * d.tail<3>();
  }
}

void DeviceCommand::setModes(CommandMode rotation, CommandMode translation,
                             const DeviceInput& now) {
  mapping_.rotation = rotation;
  mapping_.translation = translation;
  reanchor(target_, now);
}

namespace {
// v outside a dead band of radius r, zero inside it. Outside, the whole displacement counts (not
// only the excess), so that the scripted and the operators' larger commands are what they were:
// the cost is a step of rate * r at the edge (2 mm/s for the default), below what a hand notices.
Vector3 beyond(const Vector3& v, double r) { return v.norm() > r ? v : Vector3::Zero(); }
}  // namespace

const SE3& DeviceCommand::step(const DeviceInput& in, double dt) {
  if (in.clutch) {  // freeze the target, let the device re-index
    reanchor(target_, in);
    return target_;
  }
  const Vector6 d = displacementW(in);
  if (mapping_.rotation == CommandMode::kTwist) {
    ref_.R =
        lie::so3Exp(mapping_.rate_angular * dt * beyond(d.head<3>(), mapping_.dead_band_angular)) *
        ref_.R;
    target_.R = ref_.R;
  } else {
    target_.R = lie::so3Exp(mapping_.scale_angular * d.head<3>()) * ref_.R;
  }
  if (mapping_.translation == CommandMode::kTwist) {
    ref_.p += mapping_.rate_linear * dt * beyond(d.tail<3>(), mapping_.dead_band_linear);
    target_.p = ref_.p;
  } else {
    target_.p = ref_.p + mapping_.scale_linear * d.tail<3>();
  }
  return target_;
}

void OperatorInterface::configure(const OperatorConfig& config) {
  const FeedbackConfig& f = config.feedback;
  const char* error = nullptr;
  if (config.bimanual_device != 0 && config.bimanual_device != 1) {
    error = "operator: bimanual_device must be 0 or 1";
  } else if (!(config.dt > 0.0)) {
    error = "operator: dt must be > 0";
  } else if (!(f.max_force >= 0.0 && f.max_torque >= 0.0 && f.max_gripper >= 0.0)) {
    error = "operator: feedback limits must be >= 0";
  } else if (!(f.round_trip_delay >= 0.0 && f.delay_damping_budget_linear > 0.0 &&
               f.delay_damping_budget_angular > 0.0)) {
    error = "operator: feedback round_trip_delay must be >= 0 and the damping budgets > 0";
  }
  if (error != nullptr) throw std::runtime_error(error);
  config_ = config;
  config_.feedback = delayScaledFeedback(f);
}

namespace {
bool finite(const DeviceInput& d) {
  return d.X_base_dev.p.allFinite() && d.X_base_dev.R.allFinite() && d.twist.allFinite() &&
         std::isfinite(d.gripper);
}
}  // namespace

Status OperatorInterface::reset(const SE3& X_W_L, const SE3& X_W_R,
                                const std::array<DeviceInput, 2>& now) noexcept {
  if (!(X_W_L.p.allFinite() && X_W_L.R.allFinite() && X_W_R.p.allFinite() && X_W_R.R.allFinite())) {
    return Status::kNonFiniteTarget;
  }
  if (!finite(now[0]) || !finite(now[1])) return Status::kNonFiniteDevice;
  cmd_[0].init(config_.device[0], X_W_L, now[0]);
  cmd_[1].init(config_.device[1], X_W_R, now[1]);
  mode_ = OperationMode::kIndependent;
  targets_ = OperatorTargets{X_W_L, X_W_R, X_W_L, mode_};
  return Status::kOk;
}

void OperatorInterface::setOperationMode(OperationMode mode, const SE3& X_W_O_now,
                                         const std::array<DeviceInput, 2>& now) {
  if (mode == mode_) return;
  const int b = config_.bimanual_device;
  if (mode == OperationMode::kBimanual) {
    const SE3 X_O_W = X_W_O_now.inverse();
    X_O_L_ = X_O_W * targets_.X_W_L;
    X_O_R_ = X_O_W * targets_.X_W_R;
    targets_.X_W_O = X_W_O_now;
    cmd_[b].reanchor(X_W_O_now, now[b]);
  } else {
    cmd_[0].reanchor(targets_.X_W_L, now[0]);
    cmd_[1].reanchor(targets_.X_W_R, now[1]);
  }
  mode_ = mode;
  targets_.mode = mode;
}

void OperatorInterface::setObjectTarget(const SE3& X_W_O, const std::array<DeviceInput, 2>& now) {
  if (mode_ != OperationMode::kBimanual) return;
  const int b = config_.bimanual_device;
  targets_.X_W_O = X_W_O;
  targets_.X_W_L = X_W_O * X_O_L_;
  targets_.X_W_R = X_W_O * X_O_R_;
  cmd_[b].reanchor(X_W_O, now[b]);
}

void OperatorInterface::setCommandModes(int device, CommandMode rotation, CommandMode translation,
                                        const std::array<DeviceInput, 2>& now) {
  if (device != 0 && device != 1) return;
  cmd_[device].setModes(rotation, translation, now[device]);
}

void OperatorInterface::step(const std::array<DeviceInput, 2>& in, const RobotFeedback& robot,
                             OperatorTargets& out, std::array<DeviceForce, 2>& forces) {
  const double dt = config_.dt;
  if (mode_ == OperationMode::kIndependent) {
    targets_.X_W_L = cmd_[0].step(in[0], dt);
    targets_.X_W_R = cmd_[1].step(in[1], dt);
    targets_.X_W_O = targets_.X_W_L;  // no object target in this mode; kept continuous
    forces[0] = feedback(0, in[0], targets_.X_W_L, robot.X_W_hand_adapted[0]);
    forces[1] = feedback(1, in[1], targets_.X_W_R, robot.X_W_hand_adapted[1]);
  } else {
    const int b = config_.bimanual_device, o = 1 - b;
    targets_.X_W_O = cmd_[b].step(in[b], dt);
    targets_.X_W_L = targets_.X_W_O * X_O_L_;
    targets_.X_W_R = targets_.X_W_O * X_O_R_;
    cmd_[o].reanchor(o == 0 ? targets_.X_W_L : targets_.X_W_R, in[o]);
    forces[b] = feedback(b, in[b], targets_.X_W_O, robot.X_W_O_adapted);
    forces[o] = feedback(o, in[o], cmd_[o].target(), cmd_[o].target());  // centring only
  }
  out = targets_;
}

namespace {
bool limitNorm(Vector3& v, double max) {
  const double n = v.norm();
  if (n > max) {
    v *= max / n;
    return true;
  }
  return false;
}
}  // namespace

FeedbackConfig delayScaledFeedback(const FeedbackConfig& f) {
  FeedbackConfig out = f;
  const double T = f.round_trip_delay;
  if (!(T > 0.0)) return out;
  // Pose-mode centring and twist-mode centring never act together on one part: the larger counts.
  const double k_lin = std::max(f.centring_linear, f.centring_linear_pose) + f.limit_linear;
  const double k_ang = std::max(f.centring_angular, f.centring_angular_pose) + f.limit_angular;
  const double s_lin =
      std::min(1.0, f.delay_damping_budget_linear / (k_lin * T + f.damping_linear));
  const double s_ang =
      std::min(1.0, f.delay_damping_budget_angular / (k_ang * T + f.damping_angular));
  out.centring_linear *= s_lin;
  out.centring_linear_pose *= s_lin;
  out.limit_linear *= s_lin;
  out.damping_linear *= s_lin;
  out.centring_angular *= s_ang;
  out.centring_angular_pose *= s_ang;
  out.limit_angular *= s_ang;
  out.damping_angular *= s_ang;
  return out;
}

DeviceForce OperatorInterface::feedback(int device, const DeviceInput& in, const SE3& X_W_commanded,
                                        const SE3& X_W_adapted) const {
  const FeedbackConfig& f = config_.feedback;
  const DeviceMapping& map = cmd_[device].mapping();
  const bool rot_twist = map.rotation == CommandMode::kTwist;
  const bool lin_twist = map.translation == CommandMode::kTwist;
  // Centring towards the nominal pose, in the base axes: -k (dev (-) nominal) - D twist.
  const Vector6 d = lie::poseError(in.X_base_dev, map.X_base_nominal);
  DeviceForce out;
  out.torque = -(rot_twist ? f.centring_angular : f.centring_angular_pose) * d.head<3>() -
               f.damping_angular * in.twist.head<3>();
  out.force = -(lin_twist ? f.centring_linear : f.centring_linear_pose) * d.tail<3>() -
              f.damping_linear * in.twist.tail<3>();
  // Pull towards where the robot really is (adapted) from where it was commanded, world -> base.
  const Vector6 gap_W = lie::poseError(X_W_adapted, X_W_commanded);
  const Matrix3 R_base_W = map.R_W_base.transpose();
  out.torque += f.limit_angular * (R_base_W * gap_W.head<3>());
  out.force += f.limit_linear * (R_base_W * gap_W.tail<3>());
  out.gripper = -f.gripper_centring * (in.gripper - f.gripper_rest);
  if (!out.force.allFinite() || !out.torque.allFinite() || !std::isfinite(out.gripper)) {
    return DeviceForce{Vector3::Zero(), Vector3::Zero(), 0.0, true};
  }
  out.saturated = limitNorm(out.force, f.max_force);
  out.saturated = limitNorm(out.torque, f.max_torque) || out.saturated;
  if (std::abs(out.gripper) > f.max_gripper) {
    out.gripper = std::copysign(f.max_gripper, out.gripper);
    out.saturated = true;
  }
  return out;
}

}  // namespace bimanual::op
