#include "bimanual/hal/can/host/can_haptic.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>

#include "bimanual/hal/clock.hpp"

namespace bimanual::hal::can {
namespace {

HapticMode toHapticMode(HapticDeviceMode m) noexcept {
  switch (m) {
    case HapticDeviceMode::kIdle:
      return HapticMode::kIdle;
    case HapticDeviceMode::kForce:
      return HapticMode::kForce;
    case HapticDeviceMode::kBrake:
      return HapticMode::kBrake;
    case HapticDeviceMode::kFault:
      return HapticMode::kOther;
  }
  return HapticMode::kOther;
}

}  // namespace

SocketCanConfig hapticHostSocketConfig(const char* ifname, std::uint8_t node) {
  SocketCanConfig c;
  std::strncpy(c.interface, ifname, sizeof c.interface - 1);
  c.filter_ids[0] = hapticStateId(node);
  c.filter_count = 1;
  return c;
}

constexpr HostLinkText kHapticText{
    "can_haptic: transport receive failed",
    "can_haptic: bus-off",
    "can_haptic: state frames missing for max_missing_cycles cycles",
    "can_haptic: no state received yet",
    "can_haptic: no fresh state this cycle",
    "can_haptic: no state from the device within start_timeout_ms",
    "can_haptic: read before start",
};

CanHaptic::CanHaptic(CanTransport& transport, const CanHapticConfig& config)
    : config_(config), link_(transport, kHapticText) {}

Status CanHaptic::open() { return link_.life().open(); }

Status CanHaptic::configure() {
  if (config_.node > kMaxNodeId)
    return Status{StatusCode::kInvalidArgument, "can_haptic: node id must be 0..15"};
  if (config_.max_missing_cycles < 1)
    return Status{StatusCode::kInvalidArgument, "can_haptic: max_missing_cycles must be >= 1"};
  if (config_.max_frames_per_read < 2)
    return Status{StatusCode::kInvalidArgument, "can_haptic: max_frames_per_read must be >= 2"};
  const HapticLimits& l = config_.limits;
  if (!(l.max_force > 0.0) || l.max_force > range::kHapticForce || !(l.max_torque > 0.0) ||
      l.max_torque > range::kHapticTorque || !(l.max_gripper_force >= 0.0) ||
      l.max_gripper_force > range::kGripperForce)
    return Status{StatusCode::kInvalidArgument,
                  "can_haptic: limits must be positive and within the protocol range"};
  return link_.life().configure();
}

void CanHaptic::forgetStream() noexcept {
  gate_ = SequenceGate{};
  link_.forgetStream(4 * config_.max_frames_per_read);
}

Status CanHaptic::start() {
  if (Status s = link_.life().start(); !s.ok()) return s;
  forgetStream();
  sample_ = HapticState{};
  if (Status s = sendCommand(HapticCommandMsg{}); !s.ok()) {  // idle: wakes the reactive device
    (void)link_.life().stop();
    return s;
  }
  return link_.awaitFirstState(config_.start_timeout_ms, [this] { return drain(); });
}

Status CanHaptic::stop() {
  if (Status s = link_.life().stop(); !s.ok()) return s;
  (void)sendCommand(HapticCommandMsg{});
  return Status::Ok();
}

bool CanHaptic::handleFrame(const CanFrame& f) noexcept {
  CanLinkCounters& counters = link_.counters();
  HapticStateMsg m;
  const CodecStatus s = decode(f, config_.node, m);
  if (s != CodecStatus::kOk) {
    counters.countReject(s);
    return false;
  }
  std::uint16_t missing = 0;
  if (!gate_.admit(m.sequence, counters, &missing)) return false;
  ++counters.frames_accepted;
  ++counters.states_completed;
  counters.lost_frames += missing;
  sample_.position = Eigen::Vector3d(m.position[0], m.position[1], m.position[2]);
  const Eigen::Quaterniond q(m.quaternion[0], m.quaternion[1], m.quaternion[2], m.quaternion[3]);
  sample_.rotation = q.normalized().toRotationMatrix();
  sample_.linear_velocity =
      Eigen::Vector3d(m.linear_velocity[0], m.linear_velocity[1], m.linear_velocity[2]);
  sample_.angular_velocity =
      Eigen::Vector3d(m.angular_velocity[0], m.angular_velocity[1], m.angular_velocity[2]);
  sample_.gripper_angle = m.gripper_angle;
  sample_.gripper_angular_velocity = m.gripper_velocity;
  sample_.buttons = m.buttons;
  sample_.mode = toHapticMode(m.mode);
  sample_.time_ns = f.timestamp_ns > 0 ? static_cast<std::uint64_t>(f.timestamp_ns)
                                       : static_cast<std::uint64_t>(monotonicNs());
  ++sample_.sequence;
  sample_.saturated = last_clipped_ || (m.status & kHapticStatusForceClamped) != 0;
  if ((m.status & kHapticStatusFault) != 0 || m.mode == HapticDeviceMode::kFault)
    link_.latch("can_haptic: device reported a fault");
  return true;
}

bool CanHaptic::drain() noexcept {
  return link_.drain(config_.max_frames_per_read,
                     [this](const CanFrame& f) { return handleFrame(f); });
}

Status CanHaptic::read(HapticState& state) noexcept {
  if (Status s = link_.requireReadable(); !s.ok()) return s;
  const ReadOutcome outcome = link_.account(drain(), config_.max_missing_cycles);
  if (outcome == ReadOutcome::kMissed || outcome == ReadOutcome::kMissedLatched)
    ++sample_.missed_cycles;
  state = sample_;
  return link_.readStatus(outcome == ReadOutcome::kFresh);
}

Status CanHaptic::sendCommand(const HapticCommandMsg& msg) noexcept {
  HapticCommandMsg m = msg;
  m.sequence = link_.nextCommandSequence();
  CanFrame f;
  if (encode(m, config_.node, f) != CodecStatus::kOk)
    return Status{StatusCode::kInternal, "can_haptic: command encode failed"};
  return link_.send(f, m.sequence);
}

Status CanHaptic::write(const HapticCommand& command) noexcept {
  HapticCommandMsg brake;
  brake.mode = HapticCommandMode::kBrake;
  if (link_.life().state() == Lifecycle::kFault) {
    (void)sendCommand(brake);
    return Status{StatusCode::kFault, link_.faultReason()};
  }
  if (link_.life().state() != Lifecycle::kRunning)
    return Status{StatusCode::kInvalidState, "can_haptic: write before start"};
  if (!command.force.allFinite() || !command.torque.allFinite() ||
      !std::isfinite(command.gripper_force)) {
    ++link_.counters().invalid_commands;
    HapticCommandMsg off;  // forces off, as the HAL contract says
    (void)sendCommand(off);
    return Status{StatusCode::kInvalidArgument, "can_haptic: command has NaN/Inf"};
  }
  HapticCommand c = command;
  const bool clipped = saturate(c, config_.limits);
  last_clipped_ = clipped;
  if (clipped) ++link_.counters().saturated_commands;
  HapticCommandMsg m;
  m.mode = c.brake ? HapticCommandMode::kBrake
                   : (c.enable ? HapticCommandMode::kForce : HapticCommandMode::kIdle);
  if (m.mode == HapticCommandMode::kForce) {
    for (int i = 0; i < 3; ++i) {
      m.force[i] = c.force[i];
      m.torque[i] = c.torque[i];
    }
    m.gripper_force = c.gripper_force;
  }
  return sendCommand(m);
}

Status CanHaptic::reset() noexcept {
  if (Status s = link_.clearFault(); !s.ok()) return s;
  forgetStream();
  return Status::Ok();
}

}  // namespace bimanual::hal::can
