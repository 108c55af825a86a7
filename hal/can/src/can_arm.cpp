#include "bimanual/hal/can/can_arm.hpp"

#include <cmath>
#include <cstring>
#include <ctime>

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

std::uint64_t monotonicNowNs() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ULL +
         static_cast<std::uint64_t>(ts.tv_nsec);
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

CanArm::CanArm(CanTransport& transport, const CanArmConfig& config)
    : transport_(transport), config_(config) {}

Status CanArm::open() { return life_.open(); }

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
  return life_.configure();
}

void CanArm::forgetStream() noexcept {
  have_kin_ = have_dyn_ = false;
  sample_gate_ = SequenceGate{};
  have_sample_ = false;
  start_sample_unread_ = false;
  missing_ = 0;
  command_sent_ = false;
  success_.reset();
  // Frames queued before now belong to an earlier session: discard them (bounded).
  CanFrame f;
  for (std::size_t i = 0; i < 4 * config_.max_frames_per_read; ++i) {
    const RxResult r = transport_.receive(f);
    if (r == RxResult::kEmpty || r == RxResult::kFailed) break;
  }
  transport_.clearBusState();
}

Status CanArm::start() {
  if (Status s = life_.start(); !s.ok()) return s;
  forgetStream();
  sample_ = ArmState{};
  fault_reason_ = "";
  // An idle command wakes the reactive drive; wait (outside the loop) for its first answer so that
  // the first cycles do not count the drive's start-up as missing frames.
  if (Status s = sendMode(ArmCommandMode::kIdle); !s.ok()) {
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
                  "can_arm: no state from the drive within start_timeout_ms"};
  }
  start_sample_unread_ = have_sample_;
  return Status::Ok();
}

Status CanArm::stop() {
  if (Status s = life_.stop(); !s.ok()) return s;
  (void)sendMode(ArmCommandMode::kIdle);
  return Status::Ok();
}

void CanArm::latch(const char* reason) noexcept {
  if (life_.state() != Lifecycle::kRunning) return;
  life_.fault();
  fault_reason_ = reason;
  ++counters_.faults_latched;
}

void CanArm::completeSample(const CanFrame& stamp_source) noexcept {
  std::uint16_t missing = 0;
  if (!sample_gate_.admit(pending_kin_.sequence, counters_, &missing)) return;
  counters_.lost_frames += missing;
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
                        : monotonicNowNs();
  ++sample_.sequence;
  success_.push(pending_dyn_.command_sequence_echo == command_seq_);
  have_sample_ = true;
  ++counters_.states_completed;
  if ((pending_dyn_.status & kArmStatusFault) != 0 || pending_dyn_.mode == ArmDeviceMode::kFault)
    latch("can_arm: drive reported a fault");
  have_kin_ = have_dyn_ = false;
}

void CanArm::handleFrame(const CanFrame& f, bool& fresh) noexcept {
  // A frame is only admissible if newer than both the last sample and the pending half.
  auto admissible = [this](std::uint16_t seq, bool have_pending, std::uint16_t pending) {
    const SequenceCheck vs_sample =
        sample_gate_.have ? checkSequence(sample_gate_.last, seq) : SequenceCheck{};
    const SequenceCheck vs_pending = have_pending ? checkSequence(pending, seq) : SequenceCheck{};
    for (const SequenceCheck& c : {vs_sample, vs_pending}) {
      if (c.verdict == SequenceVerdict::kDuplicate) {
        ++counters_.duplicates;
        return false;
      }
      if (c.verdict == SequenceVerdict::kOld) {
        ++counters_.out_of_order;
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
      if (!admissible(m.sequence, have_kin_, pending_kin_.sequence)) return;
      pending_kin_ = m;
      have_kin_ = true;
    }
  } else if (f.id == armStateDynamicsId(config_.node)) {
    ArmStateDynamicsMsg m;
    s = decode(f, config_.node, m);
    if (s == CodecStatus::kOk) {
      if (!admissible(m.sequence, have_dyn_, pending_dyn_.sequence)) return;
      pending_dyn_ = m;
      have_dyn_ = true;
    }
  } else {
    s = CodecStatus::kBadId;
  }
  if (s != CodecStatus::kOk) {
    counters_.countReject(s);
    return;
  }
  ++counters_.frames_accepted;
  if (have_kin_ && have_dyn_ && pending_kin_.sequence == pending_dyn_.sequence) {
    const std::uint64_t before = counters_.states_completed;
    completeSample(f);
    fresh = fresh || counters_.states_completed != before;
  }
}

bool CanArm::drain() noexcept {
  bool fresh = false;
  CanFrame f;
  std::size_t n = 0;
  for (; n < config_.max_frames_per_read; ++n) {
    const RxResult r = transport_.receive(f);
    if (r == RxResult::kEmpty) break;
    if (r == RxResult::kFailed) {
      latch("can_arm: transport receive failed");
      break;
    }
    if (r == RxResult::kError) {
      ++counters_.error_frames;
      continue;
    }
    handleFrame(f, fresh);
  }
  if (n == config_.max_frames_per_read) ++counters_.rx_budget_exhausted;
  if (transport_.busState() == BusState::kBusOff) {
    if (life_.state() == Lifecycle::kRunning) ++counters_.bus_off;
    latch("can_arm: bus-off");
  }
  return fresh;
}

Status CanArm::read(ArmState& state) noexcept {
  if (life_.state() != Lifecycle::kRunning && life_.state() != Lifecycle::kFault)
    return Status{StatusCode::kInvalidState, "can_arm: read before start"};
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
      success_.push(false);
      if (missing_ >= config_.max_missing_cycles) {
        latch("can_arm: state frames missing for max_missing_cycles cycles");
        sample_.mode = RobotMode::kDisconnected;
      }
    }
  }
  sample_.control_command_success_rate = success_.rate();
  sample_.tau_saturated_mask = last_saturation_;
  state = sample_;
  if (life_.state() == Lifecycle::kFault) return Status{StatusCode::kFault, fault_reason_};
  if (!have_sample_) return Status{StatusCode::kNotReady, "can_arm: no state received yet"};
  if (!fresh && missing_ > 0)
    return Status{StatusCode::kStale, "can_arm: no fresh state this cycle"};
  return Status::Ok();
}

Status CanArm::sendMode(ArmCommandMode mode) noexcept {
  ArmCommandMsg m;
  m.mode = mode;
  m.sequence = static_cast<std::uint16_t>(command_seq_ + 1);
  CanFrame f;
  if (encode(m, config_.node, f) != CodecStatus::kOk)
    return Status{StatusCode::kInternal, "can_arm: command encode failed"};
  const Status s = transport_.send(f);
  if (!s.ok()) {
    ++counters_.tx_failures;
    return s;
  }
  command_seq_ = m.sequence;
  command_sent_ = true;
  ++counters_.commands_sent;
  return Status::Ok();
}

Status CanArm::write(const ArmCommand& command) noexcept {
  if (life_.state() == Lifecycle::kFault) {
    (void)sendMode(ArmCommandMode::kHold);
    return Status{StatusCode::kFault, fault_reason_};
  }
  if (life_.state() != Lifecycle::kRunning)
    return Status{StatusCode::kInvalidState, "can_arm: write before start"};
  ArmCommandMsg m;
  m.mode = ArmCommandMode::kTorque;
  std::uint8_t mask = 0;
  for (int i = 0; i < kArmJoints; ++i) {
    const double t = command.tau_d[i];
    if (!std::isfinite(t)) {
      ++counters_.invalid_commands;
      (void)sendMode(ArmCommandMode::kHold);  // never leave the drive on a stale torque
      return Status{StatusCode::kInvalidArgument, "can_arm: tau_d has NaN/Inf"};
    }
    const double lim = config_.limits.tau_max[i];
    m.tau[i] = t > lim ? lim : (t < -lim ? -lim : t);
    if (m.tau[i] != t) mask = static_cast<std::uint8_t>(mask | (1u << i));
  }
  last_saturation_ = mask;
  if (mask != 0) ++counters_.saturated_commands;
  m.sequence = static_cast<std::uint16_t>(command_seq_ + 1);
  CanFrame f;
  if (encode(m, config_.node, f) != CodecStatus::kOk)
    return Status{StatusCode::kInternal, "can_arm: command encode failed"};
  if (Status s = transport_.send(f); !s.ok()) {
    ++counters_.tx_failures;
    return s;
  }
  command_seq_ = m.sequence;
  command_sent_ = true;
  ++counters_.commands_sent;
  return Status::Ok();
}

Status CanArm::reset() noexcept {
  if (Status s = life_.reset(); !s.ok()) return s;
  fault_reason_ = "";
  forgetStream();
  return Status::Ok();
}

}  // namespace bimanual::hal::can
