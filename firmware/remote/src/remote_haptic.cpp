#include "bimanual/firmware/remote/remote_haptic.hpp"

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>
#include <string>

#include "bimanual/control/math/lie.hpp"
#include "bimanual/hal/clock.hpp"

namespace bimanual::firmware {

using hal::Status;
using hal::StatusCode;

const char* toString(RemoteLink link) noexcept {
  switch (link) {
    case RemoteLink::kWaiting:
      return "waiting";
    case RemoteLink::kLive:
      return "live";
    case RemoteLink::kLost:
      return "lost";
    case RemoteLink::kReengage:
      return "re-engage clutch";
  }
  return "unknown";
}

const char* remoteStateProblem(const hal::HapticState& s,
                               const hal::HapticLimits& limits) noexcept {
  if (!s.position.allFinite() || !s.linear_velocity.allFinite() ||
      !s.angular_velocity.allFinite() || !std::isfinite(s.gripper_angle) ||
      !std::isfinite(s.gripper_angular_velocity)) {
    return "a device state value is not finite";
  }
  if (!lie::isRotation(s.rotation)) return "the handle rotation is not a rotation";
  if (s.position.norm() > 1.1 * limits.workspace_radius) {
    return "the handle is outside the device workspace";
  }
  if (s.gripper_angle < -0.1 * limits.gripper_max_angle ||
      s.gripper_angle > 1.1 * limits.gripper_max_angle) {
    return "the gripper angle is out of range";
  }
  return nullptr;
}

RemoteHaptic::RemoteHaptic(int device, const RemoteHapticConfig& config)
    : device_(device),
      config_(config),
      max_age_ns_(std::llround(config.max_age * 1e9)),
      in_(16),
      out_(8) {
  if (device != 0 && device != 1) {
    throw std::invalid_argument("remote haptic: device must be 0 (left) or 1 (right), not " +
                                std::to_string(device));
  }
  if (!(config.max_age > 0.0 && config.max_age <= 10.0)) {
    throw std::invalid_argument("remote haptic: max_age must be in (0, 10] s, not " +
                                std::to_string(config.max_age));
  }
  if (config.feedback_every < 1 || config.feedback_every > 1000) {
    throw std::invalid_argument("remote haptic: feedback_every must be in [1, 1000] cycles");
  }
}

Status RemoteHaptic::open() { return life_.open(); }
Status RemoteHaptic::configure() { return life_.configure(); }
Status RemoteHaptic::start() { return life_.start(); }
Status RemoteHaptic::stop() { return life_.stop(); }
Status RemoteHaptic::reset() noexcept { return life_.reset(); }

void RemoteHaptic::setLink(RemoteLink link) noexcept {
  if (link == RemoteLink::kLost && link_.load(std::memory_order_relaxed) != RemoteLink::kLost) {
    losses_.store(losses_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  }
  link_.store(link, std::memory_order_relaxed);
}

bool RemoteHaptic::post(const hal::HapticState& state, std::int64_t received_ns) noexcept {
  Sample s;
  Eigen::Map<Eigen::Vector3d>(s.position.data()) = state.position;
  Eigen::Map<Eigen::Vector3d>(s.linear_velocity.data()) = state.linear_velocity;
  Eigen::Map<Eigen::Vector3d>(s.angular_velocity.data()) = state.angular_velocity;
  Eigen::Map<Eigen::Matrix3d>(s.rotation.data()) = state.rotation;
  s.gripper_angle = state.gripper_angle;
  s.gripper_angular_velocity = state.gripper_angular_velocity;
  s.buttons = state.buttons;
  s.sequence = state.sequence;
  s.received_ns = received_ns;
  return in_.tryPush(s);
}

hal::HapticState RemoteHaptic::stateOf(const Sample& s) noexcept {
  hal::HapticState h;
  h.position = Eigen::Map<const Eigen::Vector3d>(s.position.data());
  h.linear_velocity = Eigen::Map<const Eigen::Vector3d>(s.linear_velocity.data());
  h.angular_velocity = Eigen::Map<const Eigen::Vector3d>(s.angular_velocity.data());
  h.rotation = Eigen::Map<const Eigen::Matrix3d>(s.rotation.data());
  h.gripper_angle = s.gripper_angle;
  h.gripper_angular_velocity = s.gripper_angular_velocity;
  h.buttons = s.buttons;
  return h;
}

// The newest state the link queued; an old or repeated sequence (a replay) is ignored.
void RemoteHaptic::takeNewest() noexcept {
  Sample s;
  while (in_.tryPop(s)) {
    if (have_sample_ && s.sequence <= newest_.sequence) continue;
    newest_ = s;
    have_sample_ = true;
    fresh_since_loss_ = true;
    if (link() == RemoteLink::kReengage && (s.buttons & hal::kButtonClutch) != 0) {
      clutch_pressed_ = true;
    }
  }
}

// waiting -> live (one anchoring cycle) -> lost (too old) -> re-engage (fresh again) -> live
// (the clutch pressed, then released).
void RemoteHaptic::updateLink(std::int64_t now_ns) noexcept {
  const RemoteLink link = this->link();
  if (!have_sample_) return;
  const bool old = now_ns - newest_.received_ns > max_age_ns_;
  const bool clutch = (newest_.buttons & hal::kButtonClutch) != 0;
  if (old) {
    if (link != RemoteLink::kLost) {
      setLink(RemoteLink::kLost);
      fresh_since_loss_ = false;
      clutch_pressed_ = false;
    }
  } else if (link == RemoteLink::kWaiting) {
    setLink(RemoteLink::kLive);
    anchor_cycle_ = true;
  } else if (link == RemoteLink::kLost && fresh_since_loss_) {
    setLink(RemoteLink::kReengage);
    clutch_pressed_ = clutch;
  } else if (link == RemoteLink::kReengage && clutch_pressed_ && !clutch) {
    setLink(RemoteLink::kLive);
  }
}

Status RemoteHaptic::read(hal::HapticState& state) noexcept {
  if (Status s = life_.requireRunning(); !s) return s;
  takeNewest();
  updateLink(hal::monotonicNs());
  const RemoteLink link = this->link();
  state = have_sample_ ? stateOf(newest_) : hal::HapticState{};
  state.time_ns = static_cast<std::uint64_t>(hal::monotonicNs());
  state.sequence = ++sequence_;
  state.missed_cycles = 0;
  state.mode =
      link == RemoteLink::kLive && enabled_ ? hal::HapticMode::kForce : hal::HapticMode::kIdle;
  if (link != RemoteLink::kLive || anchor_cycle_) {
    // Holding: at rest, clutch held, so that the targets freeze and re-anchor.
    state.buttons |= hal::kButtonClutch;
    state.linear_velocity.setZero();
    state.angular_velocity.setZero();
    state.gripper_angular_velocity = 0.0;
    anchor_cycle_ = false;
  }
  return Status::Ok();
}

Status RemoteHaptic::write(const hal::HapticCommand& command) noexcept {
  if (Status s = life_.requireRunning(); !s) return s;
  hal::HapticCommand c;
  Status result = Status::Ok();
  if (!command.force.allFinite() || !command.torque.allFinite() ||
      !std::isfinite(command.gripper_force)) {
    result = Status{StatusCode::kInvalidArgument, "haptic command contains NaN or Inf; forces off"};
  } else {
    c = command;
    (void)hal::saturate(c, config_.limits);
  }
  if (link() != RemoteLink::kLive || c.brake) c = hal::HapticCommand{};  // no force when held
  enabled_ = c.enable;
  if (++writes_ % static_cast<std::uint64_t>(config_.feedback_every) == 0) {
    RemoteFeedback f;
    if (enabled_) {
      Eigen::Map<Eigen::Vector3d>(f.force_D.data()) = c.force;
      Eigen::Map<Eigen::Vector3d>(f.torque_D.data()) = c.torque;
    }
    f.enabled = enabled_;
    f.link = link();
    f.state_sequence = have_sample_ ? newest_.sequence : 0;
    f.stamp_ns = hal::monotonicNs();
    (void)out_.tryPush(f);  // a link that does not drain loses old feedback, never time
  }
  return result;
}

}  // namespace bimanual::firmware
