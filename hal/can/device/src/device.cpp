#include "bimanual/hal/can/device/device.hpp"

#include <cmath>

namespace bimanual::hal::can {
namespace {
double clampAbs(double v, double lim) noexcept { return v > lim ? lim : (v < -lim ? -lim : v); }
}  // namespace

// ------------------------------------------------------------------ plants
DoubleIntegratorArm::DoubleIntegratorArm() {
  inertia = {0.8, 0.8, 0.6, 0.6, 0.1, 0.1, 0.05};
  damping = {2.0, 2.0, 1.5, 1.5, 0.3, 0.3, 0.1};
  q = {0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785};
}

void DoubleIntegratorArm::step(const ArmCommandMsg& cmd, double dt) noexcept {
  for (int i = 0; i < hal::kArmJoints; ++i) {
    switch (cmd.mode) {
      case ArmCommandMode::kTorque:
        tau[i] = cmd.tau[i];
        break;
      case ArmCommandMode::kHold:
        tau[i] = -20.0 * inertia[i] / 0.05 * dq[i] * 0.05;
        break;
      case ArmCommandMode::kIdle:
        tau[i] = 0.0;
        dq[i] = 0.0;
        break;
    }
    const double ddq = (tau[i] - damping[i] * dq[i]) / inertia[i];
    dq[i] = clampAbs(dq[i] + ddq * dt, 0.9 * range::kJointVelocity);
    q[i] = clampAbs(q[i] + dq[i] * dt, 0.9 * range::kJointPosition);
  }
  mode = cmd.mode == ArmCommandMode::kTorque ? ArmDeviceMode::kTorque
         : cmd.mode == ArmCommandMode::kHold ? ArmDeviceMode::kHold
                                             : ArmDeviceMode::kIdle;
}

void DoubleIntegratorArm::measure(ArmStateKinematicsMsg& kin,
                                  ArmStateDynamicsMsg& dyn) const noexcept {
  kin.mode = dyn.mode = mode;
  kin.q = q;
  kin.dq = dq;
  for (int i = 0; i < hal::kArmJoints; ++i) dyn.tau_J[i] = clampAbs(tau[i], range::kJointTorque);
  dyn.wrench_F = {};
}

void PointMassHaptic::step(const HapticCommandMsg& cmd, double dt) noexcept {
  const bool force = cmd.mode == HapticCommandMode::kForce;
  for (int i = 0; i < 3; ++i) {
    const double f = (force ? cmd.force[i] : 0.0) - 5.0 * v[i];  // 1 kg, hand damping 5 N*s/m
    v[i] = cmd.mode == HapticCommandMode::kBrake ? 0.0 : clampAbs(v[i] + f * dt, 2.5);
    p[i] = clampAbs(p[i] + v[i] * dt, 0.1);
  }
  yaw = std::fmod(yaw + 0.1 * dt, 6.283185307179586);
  const double g = (force ? cmd.gripper_force : 0.0) - 0.5 * gripper_vel;
  gripper_vel = clampAbs(gripper_vel + 10.0 * g * dt, 5.0);
  gripper = gripper + gripper_vel * dt;
  if (gripper < 0.0 || gripper > 0.5) {
    gripper = gripper < 0.0 ? 0.0 : 0.5;
    gripper_vel = 0.0;
  }
  mode = force                                   ? HapticDeviceMode::kForce
         : cmd.mode == HapticCommandMode::kBrake ? HapticDeviceMode::kBrake
                                                 : HapticDeviceMode::kIdle;
}

void PointMassHaptic::measure(HapticStateMsg& s) const noexcept {
  s.mode = mode;
  s.position = p;
  s.linear_velocity = v;
  s.quaternion = {std::cos(0.5 * yaw), 0.0, 0.0, std::sin(0.5 * yaw)};
  s.angular_velocity = {0.0, 0.0, 0.1};
  s.gripper_angle = gripper;
  s.gripper_velocity = gripper_vel;
  s.buttons = buttons;
}

// ------------------------------------------------------------------ devices
ArmDevice::ArmDevice(CanTransport& transport, ArmPlant& plant, std::uint8_t node,
                     double dt) noexcept
    : transport_(transport), plant_(plant), node_(node), dt_(dt) {}

void ArmDevice::serve(const ArmCommandMsg& cmd) noexcept {
  plant_.step(cmd, dt_);
  if (deferred_) {
    reply_pending_ = true;
    pending_echo_ = cmd.sequence;
    return;
  }
  sendState(cmd.sequence);
}

void ArmDevice::reply() noexcept {
  if (!reply_pending_) return;
  reply_pending_ = false;
  sendState(pending_echo_);
}

void ArmDevice::sendState(std::uint16_t echo) noexcept {
  ArmStateKinematicsMsg kin;
  ArmStateDynamicsMsg dyn;
  plant_.measure(kin, dyn);
  ++state_seq_;
  kin.sequence = dyn.sequence = state_seq_;
  dyn.command_sequence_echo = echo;
  if (rejected_since_last_)
    dyn.status = static_cast<std::uint16_t>(dyn.status | kArmStatusCommandRejected);
  rejected_since_last_ = false;
  CanFrame a, b;
  if (encode(kin, node_, a) != CodecStatus::kOk || encode(dyn, node_, b) != CodecStatus::kOk) {
    ++counters_.tx_failures;
    return;
  }
  const bool ok_a = transport_.send(a).ok();
  const bool ok_b = transport_.send(b).ok();
  if (!ok_a || !ok_b) ++counters_.tx_failures;
  ++counters_.states_sent;
}

int ArmDevice::poll() noexcept {
  int served = 0;
  CanFrame f;
  for (int guard = 0; guard < 4096 && !reply_pending_; ++guard) {
    const RxResult r = transport_.receive(f);
    if (r == RxResult::kEmpty || r == RxResult::kFailed) break;
    if (r == RxResult::kError) continue;
    if (f.id != armCommandId(node_)) {
      ++counters_.foreign_frames;
      continue;
    }
    ArmCommandMsg cmd;
    if (decode(f, node_, cmd) != CodecStatus::kOk) {
      ++counters_.commands_rejected;
      rejected_since_last_ = true;
      continue;
    }
    if (have_cmd_) {
      const SequenceCheck c = checkSequence(last_cmd_, cmd.sequence);
      if (!c.accept()) {
        ++counters_.commands_out_of_order;
        rejected_since_last_ = true;
        continue;
      }
      counters_.commands_lost += c.missing;
    }
    have_cmd_ = true;
    last_cmd_ = cmd.sequence;
    ++counters_.commands_accepted;
    serve(cmd);
    ++served;
  }
  return served;
}

HapticDevice::HapticDevice(CanTransport& transport, HapticPlant& plant, std::uint8_t node,
                           double dt) noexcept
    : transport_(transport), plant_(plant), node_(node), dt_(dt) {}

int HapticDevice::poll() noexcept {
  int served = 0;
  CanFrame f;
  for (int guard = 0; guard < 4096 && !reply_pending_; ++guard) {
    const RxResult r = transport_.receive(f);
    if (r == RxResult::kEmpty || r == RxResult::kFailed) break;
    if (r == RxResult::kError) continue;
    if (f.id != hapticCommandId(node_)) {
      ++counters_.foreign_frames;
      continue;
    }
    HapticCommandMsg cmd;
    if (decode(f, node_, cmd) != CodecStatus::kOk) {
      ++counters_.commands_rejected;
      rejected_since_last_ = true;
      continue;
    }
    if (have_cmd_) {
      const SequenceCheck c = checkSequence(last_cmd_, cmd.sequence);
      if (!c.accept()) {
        ++counters_.commands_out_of_order;
        rejected_since_last_ = true;
        continue;
      }
      counters_.commands_lost += c.missing;
    }
    have_cmd_ = true;
    last_cmd_ = cmd.sequence;
    ++counters_.commands_accepted;
    plant_.step(cmd, dt_);
    ++served;
    if (deferred_) {
      reply_pending_ = true;
      pending_echo_ = cmd.sequence;
      break;
    }
    sendState(cmd.sequence);
  }
  return served;
}

void HapticDevice::reply() noexcept {
  if (!reply_pending_) return;
  reply_pending_ = false;
  sendState(pending_echo_);
}

void HapticDevice::sendState(std::uint16_t echo) noexcept {
  HapticStateMsg s;
  plant_.measure(s);
  s.sequence = ++state_seq_;
  s.command_sequence_echo = echo;
  if (rejected_since_last_)
    s.status = static_cast<std::uint16_t>(s.status | kHapticStatusCommandRejected);
  rejected_since_last_ = false;
  CanFrame out;
  if (encode(s, node_, out) != CodecStatus::kOk || !transport_.send(out).ok())
    ++counters_.tx_failures;
  ++counters_.states_sent;
}

}  // namespace bimanual::hal::can
