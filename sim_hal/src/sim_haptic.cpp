#include "bimanual/sim/sim_haptic.hpp"

#include <cmath>

namespace bimanual::sim {

using hal::Status;
using hal::StatusCode;

SimHaptic::SimHaptic(SimWorld& world, int device)
    : world_(world), device_(device), limits_(world.config().haptic.limits) {
  world_.addStepHook([](void* self) noexcept { static_cast<SimHaptic*>(self)->afterStep(); }, this);
}

SimHaptic::~SimHaptic() { world_.removeStepHook(this); }

Status SimHaptic::open() { return life_.open(); }
Status SimHaptic::configure() { return life_.configure(); }
Status SimHaptic::start() {
  Status s = life_.start();
  if (s) world_.device(device_).setCommand(hal::HapticCommand{});  // forces off
  fresh_command_ = true;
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
  world_.device(device_).setCommand(c);
  fresh_command_ = true;
  return Status::Ok();
}

void SimHaptic::afterStep() noexcept {
  if (!life_.running()) return;
  if (!fresh_command_) ++missed_;
  fresh_command_ = false;
}

Status SimHaptic::read(hal::HapticState& state) noexcept {
  if (Status s = life_.requireRunning(); !s) return s;
  const HapticDeviceSim& d = world_.device(device_);
  const HapticDeviceSim::State& s = d.state();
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
