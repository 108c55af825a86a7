#include "bimanual/sim_hal/devices/sim_haptic.hpp"

#include <algorithm>
#include <cmath>

namespace bimanual::sim {

using hal::Status;
using hal::StatusCode;

namespace {
// SimWorld::create refused delays longer than the ring (hapticDelayError): the clamp only guards.
int delaySteps(double delay, double dt) {
  return std::clamp(static_cast<int>(std::lround(delay / dt)), 0, kMaxHapticDelaySteps);
}
}  // namespace

SimHaptic::SimHaptic(SimWorld& world, int device)
    : world_(world),
      device_(device),
      limits_(world.config().haptic.limits),
      command_delay_steps_(delaySteps(world.config().haptic.command_delay, world.config().dt)),
      feedback_delay_steps_(delaySteps(world.config().haptic.feedback_delay, world.config().dt)) {
  world_.addStepHook([](void* self) noexcept { static_cast<SimHaptic*>(self)->afterStep(); }, this);
}

SimHaptic::~SimHaptic() { world_.removeStepHook(this); }

Status SimHaptic::open() { return life_.open(); }
Status SimHaptic::configure() { return life_.configure(); }
Status SimHaptic::start() {
  Status s = life_.start();
  if (s) world_.device(device_).setCommand(hal::HapticCommand{});  // forces off
  fresh_command_ = true;
  commands_.fill(hal::HapticCommand{});
  first_state_step_ = world_.steps();
  recordState();
  return s;
}
Status SimHaptic::stop() {
  Status s = life_.stop();
  if (s) world_.device(device_).setCommand(hal::HapticCommand{});
  return s;
}
Status SimHaptic::reset() noexcept { return life_.reset(); }

Status SimHaptic::write(const hal::HapticCommand& command) noexcept {
  if (Status s = life_.requireRunning(); !s) return s;
  if (!command.force.allFinite() || !command.torque.allFinite() ||
      !std::isfinite(command.gripper_force)) {
    world_.device(device_).setCommand(hal::HapticCommand{});
    return Status{StatusCode::kInvalidArgument, "haptic command contains NaN or Inf; forces off"};
  }
  hal::HapticCommand c = command;
  saturated_ = hal::saturate(c, limits_);
  if (feedback_delay_steps_ == 0) {
    world_.device(device_).setCommand(c);
  } else {
    commands_[world_.steps() % kRing] = c;
  }
  fresh_command_ = true;
  return Status::Ok();
}

void SimHaptic::afterStep() noexcept {
  if (!life_.running()) return;
  if (!fresh_command_) ++missed_;
  fresh_command_ = false;
  recordState();
  // The command written at step k acts from step k + 1 + delay on (without delay: from k + 1).
  const std::uint64_t now = world_.steps();
  if (feedback_delay_steps_ > 0 && now >= first_state_step_ + feedback_delay_steps_) {
    world_.device(device_).setCommand(commands_[(now - feedback_delay_steps_) % kRing]);
  }
}

void SimHaptic::recordState() noexcept {
  const HapticDeviceSim& d = world_.device(device_);
  const HapticDeviceSim::State& s = d.state();
  hal::HapticState& state = states_[world_.steps() % kRing];
  state.position = s.x;
  state.rotation = s.R;
  state.linear_velocity = s.v;
  state.angular_velocity = s.w;
  state.gripper_angle = s.g;
  state.gripper_angular_velocity = s.gdot;
  state.buttons = d.buttons();
  state.mode = d.mode();
  state.time_ns =
      world_.steps() * static_cast<std::uint64_t>(std::llround(world_.config().dt * 1e9));
}

Status SimHaptic::read(hal::HapticState& state) noexcept {
  if (Status s = life_.requireRunning(); !s) return s;
  if (command_delay_steps_ == 0) recordState();  // the live state (also between world steps)
  // The sample of command_delay_steps_ ago, or the first one while the history is shorter.
  const std::uint64_t now = world_.steps();
  const std::uint64_t at =
      now - std::min<std::uint64_t>(now - first_state_step_, command_delay_steps_);
  state = states_[at % kRing];  // the device's fields; the link's counters follow
  if (last_step_read_ != world_.steps()) {
    ++sequence_;
    last_step_read_ = world_.steps();
  }
  state.sequence = sequence_;
  state.missed_cycles = missed_;
  state.saturated = saturated_;
  return Status::Ok();
}

}  // namespace bimanual::sim
