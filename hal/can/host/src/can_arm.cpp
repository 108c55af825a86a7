#include "bimanual/hal/can/host/can_arm.hpp"

#include <cmath>
#include <cstring>

#include "bimanual/hal/clock.hpp"

namespace bimanual::hal::can {
namespace {

RobotMode toRobotMode(ArmDeviceMode m) noexcept {
  switch (m) {
    case ArmDeviceMode::kIdle:
      return RobotMode::kIdle;
    case ArmDeviceMode::kTorque:
      return RobotMode::kMove;
    case ArmDeviceMode::kHold:
      return RobotMode::kReflex;
    case ArmDeviceMode::kFault:
      return RobotMode::kReflex;
  }
  return RobotMode::kOther;
}

}  // namespace

SocketCanConfig armHostSocketConfig(const char* ifname, std::uint8_t node) {
  SocketCanConfig c;
  std::strncpy(c.interface, ifname, sizeof c.interface - 1);
  c.filter_ids[0] = armStateKinematicsId(node);
  c.filter_ids[1] = armStateDynamicsId(node);
  c.filter_count = 2;
  return c;
}

constexpr HostLinkText kArmText{
    "can_arm: transport receive failed",
    "can_arm: bus-off",
    "can_arm: state frames missing for max_missing_cycles cycles",
    "can_arm: no state received yet",
    "can_arm: no fresh state this cycle",
    "can_arm: no state from the drive within start_timeout_ms",
    "can_arm: read before start",
};

CanArm::CanArm(CanTransport& transport, const CanArmConfig& config)
    : config_(config), link_(transport, kArmText) {}

Status CanArm::open() { return link_.life().open(); }

Status CanArm::configure() {
  if (config_.node > kMaxNodeId)
    return Status{StatusCode::kInvalidArgument, "can_arm: node id must be 0..15"};
  if (config_.max_missing_cycles < 1)
    return Status{StatusCode::kInvalidArgument, "can_arm: max_missing_cycles must be >= 1"};
  if (config_.max_frames_per_read < 4)
    return Status{StatusCode::kInvalidArgument, "can_arm: max_frames_per_read must be >= 4"};
  for (int i = 0; i < kArmJoints; ++i) {
    const double t = config_.limits.tau_max[i];
    if (!(t > 0.0) || t > range::kJointTorque)
      return Status{StatusCode::kInvalidArgument, "can_arm: tau_max must be in (0, 200] N*m"};
  }
  return link_.life().configure();
}

void CanArm::forgetStream() noexcept {
  have_kin_ = have_dyn_ = false;
  sample_gate_ = SequenceGate{};
  success_.reset();
  link_.forgetStream(4 * config_.max_frames_per_read);
}

Status CanArm::start() {
  if (Status s = link_.life().start(); !s.ok()) return s;
  forgetStream();
  sample_ = ArmState{};
  // An idle command wakes the reactive drive; wait (outside the loop) for its first answer so that
  // the first cycles do not count the drive's start-up as missing frames.
  if (Status s = sendMode(ArmCommandMode::kIdle); !s.ok()) {
    (void)link_.life().stop();
    return s;
  }
  return link_.awaitFirstState(config_.start_timeout_ms, [this] { return drain(); });
}

Status CanArm::stop() {
  if (Status s = link_.life().stop(); !s.ok()) return s;
  (void)sendMode(ArmCommandMode::kIdle);
  return Status::Ok();
}

void CanArm::completeSample(const CanFrame& stamp_source) noexcept {
  CanLinkCounters& counters = link_.counters();
  std::uint16_t missing = 0;
  if (!sample_gate_.admit(pending_kin_.sequence, counters, &missing)) return;
  counters.lost_frames += missing;
  for (int i = 0; i < kArmJoints; ++i) {
    sample_.q[i] = pending_kin_.q[i];
    sample_.dq[i] = pending_kin_.dq[i];
    sample_.tau_J[i] = pending_dyn_.tau_J[i];
  }
  // The drive has no model: the external joint torque estimate is not on the bus (see protocol).
  sample_.tau_ext_hat.setZero();
  for (int i = 0; i < 6; ++i) sample_.F_ext_hand[i] = pending_dyn_.wrench_F[i];
  sample_.mode = toRobotMode(pending_dyn_.mode);
  sample_.time_ns = stamp_source.timestamp_ns > 0
                        ? static_cast<std::uint64_t>(stamp_source.timestamp_ns)
                        : static_cast<std::uint64_t>(monotonicNs());
  ++sample_.sequence;
  success_.push(pending_dyn_.command_sequence_echo == link_.commandSequence());
  ++counters.states_completed;
  if ((pending_dyn_.status & kArmStatusFault) != 0 || pending_dyn_.mode == ArmDeviceMode::kFault)
    link_.latch("can_arm: drive reported a fault");
  have_kin_ = have_dyn_ = false;
}

bool CanArm::handleFrame(const CanFrame& f) noexcept {
  CanLinkCounters& counters = link_.counters();
  // A frame is only admissible if newer than both the last sample and the pending half.
  auto admissible = [&](std::uint16_t seq, bool have_pending, std::uint16_t pending) {
    const SequenceCheck vs_sample =
        sample_gate_.have ? checkSequence(sample_gate_.last, seq) : SequenceCheck{};
    const SequenceCheck vs_pending = have_pending ? checkSequence(pending, seq) : SequenceCheck{};
    for (const SequenceCheck& c : {vs_sample, vs_pending}) {
      if (c.verdict == SequenceVerdict::kDuplicate) {
        ++counters.duplicates;
        return false;
      }
      if (c.verdict == SequenceVerdict::kOld) {
        ++counters.out_of_order;
        return false;
      }
    }
    return true;
  };
  CodecStatus s;
  if (f.id == armStateKinematicsId(config_.node)) {
    ArmStateKinematicsMsg m;
    s = decode(f, config_.node, m);
    if (s == CodecStatus::kOk) {
      if (!admissible(m.sequence, have_kin_, pending_kin_.sequence)) return false;
      pending_kin_ = m;
      have_kin_ = true;
    }
  } else if (f.id == armStateDynamicsId(config_.node)) {
    ArmStateDynamicsMsg m;
    s = decode(f, config_.node, m);
    if (s == CodecStatus::kOk) {
      if (!admissible(m.sequence, have_dyn_, pending_dyn_.sequence)) return false;
      pending_dyn_ = m;
      have_dyn_ = true;
    }
  } else {
    s = CodecStatus::kBadId;
  }
  if (s != CodecStatus::kOk) {
    counters.countReject(s);
    return false;
  }
  ++counters.frames_accepted;
  if (!have_kin_ || !have_dyn_ || pending_kin_.sequence != pending_dyn_.sequence) return false;
  const std::uint64_t before = counters.states_completed;
  completeSample(f);
  return counters.states_completed != before;
}

bool CanArm::drain() noexcept {
  return link_.drain(config_.max_frames_per_read,
                     [this](const CanFrame& f) { return handleFrame(f); });
}

Status CanArm::read(ArmState& state) noexcept {
  if (Status s = link_.requireReadable(); !s.ok()) return s;
  const ReadOutcome outcome = link_.account(drain(), config_.max_missing_cycles);
  if (outcome == ReadOutcome::kMissed || outcome == ReadOutcome::kMissedLatched) {
    ++sample_.missed_cycles;
    success_.push(false);
  }
  if (outcome == ReadOutcome::kMissedLatched) sample_.mode = RobotMode::kDisconnected;
  sample_.control_command_success_rate = success_.rate();
  sample_.tau_saturated_mask = last_saturation_;
  state = sample_;
  return link_.readStatus(outcome == ReadOutcome::kFresh);
}

Status CanArm::sendMode(ArmCommandMode mode) noexcept {
  ArmCommandMsg m;
  m.mode = mode;
  return send(m);
}

Status CanArm::send(ArmCommandMsg& m) noexcept {
  m.sequence = link_.nextCommandSequence();
  CanFrame f;
  if (encode(m, config_.node, f) != CodecStatus::kOk)
    return Status{StatusCode::kInternal, "can_arm: command encode failed"};
  return link_.send(f, m.sequence);
}

Status CanArm::write(const ArmCommand& command) noexcept {
  if (link_.life().state() == Lifecycle::kFault) {
    (void)sendMode(ArmCommandMode::kHold);
    return Status{StatusCode::kFault, link_.faultReason()};
  }
  if (link_.life().state() != Lifecycle::kRunning)
    return Status{StatusCode::kInvalidState, "can_arm: write before start"};
  ArmCommandMsg m;
  m.mode = ArmCommandMode::kTorque;
  std::uint8_t mask = 0;
  for (int i = 0; i < kArmJoints; ++i) {
    const double t = command.tau_d[i];
    if (!std::isfinite(t)) {
      ++link_.counters().invalid_commands;
      (void)sendMode(ArmCommandMode::kHold);  // never leave the drive on a stale torque
      return Status{StatusCode::kInvalidArgument, "can_arm: tau_d has NaN/Inf"};
    }
    const double lim = config_.limits.tau_max[i];
    m.tau[i] = t > lim ? lim : (t < -lim ? -lim : t);
    if (m.tau[i] != t) mask = static_cast<std::uint8_t>(mask | (1u << i));
  }
  last_saturation_ = mask;
  if (mask != 0) ++link_.counters().saturated_commands;
  return send(m);
}

Status CanArm::reset() noexcept {
  if (Status s = link_.clearFault(); !s.ok()) return s;
  forgetStream();
  return Status::Ok();
}

}  // namespace bimanual::hal::can
