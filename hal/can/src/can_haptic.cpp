#include "bimanual/hal/can/can_haptic.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <ctime>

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

std::uint64_t monotonicNowNs() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ULL +
         static_cast<std::uint64_t>(ts.tv_nsec);
}

}  // namespace

SocketCanConfig hapticHostSocketConfig(const char* ifname, std::uint8_t node) {
  SocketCanConfig c;
  std::strncpy(c.interface, ifname, sizeof c.interface - 1);
  c.filter_ids[0] = hapticStateId(node);
  c.filter_count = 1;
  return c;
}

CanHaptic::CanHaptic(CanTransport& transport, const CanHapticConfig& config)
    : transport_(transport), config_(config) {}

Status CanHaptic::open() { return life_.open(); }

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
  return life_.configure();
}

void CanHaptic::forgetStream() noexcept {
  gate_ = SequenceGate{};
  have_sample_ = false;
  start_sample_unread_ = false;
  missing_ = 0;
  command_sent_ = false;
  CanFrame f;
  for (std::size_t i = 0; i < 4 * config_.max_frames_per_read; ++i) {
    const RxResult r = transport_.receive(f);
    if (r == RxResult::kEmpty || r == RxResult::kFailed) break;
  }
  transport_.clearBusState();
}

Status CanHaptic::start() {
  if (Status s = life_.start(); !s.ok()) return s;
  forgetStream();
  sample_ = HapticState{};
  fault_reason_ = "";
  if (Status s = sendCommand(HapticCommandMsg{}); !s.ok()) {  // idle: wakes the reactive device
    (void)life_.stop();
    return s;
  }
  for (int waited = 0; waited < config_.start_timeout_ms && !have_sample_; ++waited) {
    const timespec ms{0, 1000000};
    nanosleep(&ms, nullptr);
    (void)drain();
  }
  if (config_.start_timeout_ms > 0 && !have_sample_) {
    (void)life_.stop();
    return Status{StatusCode::kNotReady,
                  "can_haptic: no state from the device within start_timeout_ms"};
  }
  start_sample_unread_ = have_sample_;
  return Status::Ok();
}

Status CanHaptic::stop() {
  if (Status s = life_.stop(); !s.ok()) return s;
  (void)sendCommand(HapticCommandMsg{});
  return Status::Ok();
}

void CanHaptic::latch(const char* reason) noexcept {
  if (life_.state() != Lifecycle::kRunning) return;
  life_.fault();
  fault_reason_ = reason;
  ++counters_.faults_latched;
}

bool CanHaptic::drain() noexcept {
  bool fresh = false;
  CanFrame f;
  std::size_t n = 0;
  for (; n < config_.max_frames_per_read; ++n) {
    const RxResult r = transport_.receive(f);
    if (r == RxResult::kEmpty) break;
    if (r == RxResult::kFailed) {
      latch("can_haptic: transport receive failed");
      break;
    }
    if (r == RxResult::kError) {
      ++counters_.error_frames;
      continue;
    }
    HapticStateMsg m;
    const CodecStatus s = decode(f, config_.node, m);
    if (s != CodecStatus::kOk) {
      counters_.countReject(s);
      continue;
    }
    std::uint16_t missing = 0;
    if (!gate_.admit(m.sequence, counters_, &missing)) continue;
    ++counters_.frames_accepted;
    ++counters_.states_completed;
    counters_.lost_frames += missing;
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
    sample_.time_ns =
        f.timestamp_ns > 0 ? static_cast<std::uint64_t>(f.timestamp_ns) : monotonicNowNs();
    ++sample_.sequence;
    sample_.saturated = last_clipped_ || (m.status & kHapticStatusForceClamped) != 0;
    have_sample_ = true;
    fresh = true;
    if ((m.status & kHapticStatusFault) != 0 || m.mode == HapticDeviceMode::kFault)
      latch("can_haptic: device reported a fault");
  }
  if (n == config_.max_frames_per_read) ++counters_.rx_budget_exhausted;
  if (transport_.busState() == BusState::kBusOff) {
    if (life_.state() == Lifecycle::kRunning) ++counters_.bus_off;
    latch("can_haptic: bus-off");
  }
  return fresh;
}

Status CanHaptic::read(HapticState& state) noexcept {
  if (life_.state() != Lifecycle::kRunning && life_.state() != Lifecycle::kFault)
    return Status{StatusCode::kInvalidState, "can_haptic: read before start"};
  // The sample start() waited for counts as fresh for the first read (the loop's boot).
  const bool fresh = drain() || start_sample_unread_;
  start_sample_unread_ = false;
  if (life_.state() == Lifecycle::kRunning) {
    if (fresh) {
      missing_ = 0;
    } else if (command_sent_) {
      ++missing_;
      ++sample_.missed_cycles;
      ++counters_.stale_reads;
      if (missing_ >= config_.max_missing_cycles)
        latch("can_haptic: state frames missing for max_missing_cycles cycles");
    }
  }
  state = sample_;
  if (life_.state() == Lifecycle::kFault) return Status{StatusCode::kFault, fault_reason_};
  if (!have_sample_) return Status{StatusCode::kNotReady, "can_haptic: no state received yet"};
  if (!fresh && missing_ > 0)
    return Status{StatusCode::kStale, "can_haptic: no fresh state this cycle"};
  return Status::Ok();
}

Status CanHaptic::sendCommand(const HapticCommandMsg& msg) noexcept {
  HapticCommandMsg m = msg;
  m.sequence = static_cast<std::uint16_t>(command_seq_ + 1);
  CanFrame f;
  if (encode(m, config_.node, f) != CodecStatus::kOk)
    return Status{StatusCode::kInternal, "can_haptic: command encode failed"};
  if (Status s = transport_.send(f); !s.ok()) {
    ++counters_.tx_failures;
    return s;
  }
  command_seq_ = m.sequence;
  command_sent_ = true;
  ++counters_.commands_sent;
  return Status::Ok();
}

Status CanHaptic::write(const HapticCommand& command) noexcept {
  HapticCommandMsg brake;
  brake.mode = HapticCommandMode::kBrake;
  if (life_.state() == Lifecycle::kFault) {
    (void)sendCommand(brake);
    return Status{StatusCode::kFault, fault_reason_};
  }
  if (life_.state() != Lifecycle::kRunning)
    return Status{StatusCode::kInvalidState, "can_haptic: write before start"};
  if (!command.force.allFinite() || !command.torque.allFinite() ||
      !std::isfinite(command.gripper_force)) {
    ++counters_.invalid_commands;
    HapticCommandMsg off;  // forces off, as the HAL contract says
    (void)sendCommand(off);
    return Status{StatusCode::kInvalidArgument, "can_haptic: command has NaN/Inf"};
  }
  HapticCommand c = command;
  const bool clipped = saturate(c, config_.limits);
  last_clipped_ = clipped;
  if (clipped) ++counters_.saturated_commands;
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
  if (Status s = life_.reset(); !s.ok()) return s;
  fault_reason_ = "";
  forgetStream();
  return Status::Ok();
}

}  // namespace bimanual::hal::can
