#include "bimanual/sim_hal/devices/sim_arm.hpp"

#include <cmath>

#include "bimanual/control/model/algorithms.hpp"

namespace bimanual::sim {

using hal::Status;
using hal::StatusCode;

SimArm::SimArm(SimWorld& world, int arm)
    : world_(world),
      arm_(arm),
      compensates_gravity_(world.config().arms[static_cast<std::size_t>(arm)].compensates_gravity),
      rng_(world.config().seed * 1000003u + 101u + static_cast<std::uint64_t>(arm)) {
  success_window_.fill(true);
  world_.addStepHook([](void* self) noexcept { static_cast<SimArm*>(self)->afterStep(); }, this);
}

SimArm::~SimArm() { world_.removeStepHook(this); }

Status SimArm::open() {
  if (!world_.hasArms()) return Status{StatusCode::kInvalidState, "sim world has no arms"};
  return life_.open();
}

Status SimArm::configure() {
  Status s = life_.configure();
  if (!s) return s;
  const model::ArmModel& m = world_.nominalModel(arm_);
  limits_ = hal::pandaLimits();
  limits_.q_min = m.q_min;
  limits_.q_max = m.q_max;
  limits_.dq_max = m.dq_max;
  limits_.tau_max = m.tau_max;
  return Status::Ok();
}

Status SimArm::start() {
  Status s = life_.start();
  if (!s) return s;
  tau_d_.setZero();
  applyCommand(tau_d_);
  fresh_command_ = true;
  return Status::Ok();
}

Status SimArm::stop() {
  Status s = life_.stop();
  if (s) applyCommand(hal::JointVector::Zero());  // hold against gravity only (brakes off)
  return s;
}

Status SimArm::reset() noexcept { return life_.reset(); }

void SimArm::applyCommand(const hal::JointVector& tau_d) noexcept {
  hal::JointVector tau = tau_d;
  if (compensates_gravity_) {
    hal::JointVector G;
    model::gravity(world_.nominalModel(arm_), data_, world_.armTruth(arm_).q, G);
    tau += G;
  }
  saturated_mask_ = 0;
  for (int j = 0; j < hal::kArmJoints; ++j) {
    const double lim = limits_.tau_max(j);
    if (std::abs(tau(j)) > lim) {
      tau(j) = std::copysign(lim, tau(j));
      saturated_mask_ = static_cast<std::uint8_t>(saturated_mask_ | (1u << j));
    }
  }
  world_.setArmTorque(arm_, tau);
}

Status SimArm::write(const hal::ArmCommand& command) noexcept {
  if (Status s = life_.requireRunning(); !s) return s;
  if (!command.tau_d.allFinite()) {
    return Status{StatusCode::kInvalidArgument, "tau_d contains NaN or Inf; command dropped"};
  }
  tau_d_ = command.tau_d;
  applyCommand(tau_d_);
  fresh_command_ = true;
  return Status::Ok();
}

void SimArm::afterStep() noexcept {
  if (!life_.running()) return;
  const bool ok = fresh_command_;
  if (!ok) ++missed_;
  window_ok_ += (ok ? 1 : 0) - (success_window_[static_cast<std::size_t>(window_pos_)] ? 1 : 0);
  success_window_[static_cast<std::size_t>(window_pos_)] = ok;
  window_pos_ = (window_pos_ + 1) % 100;
  fresh_command_ = false;
  // Gravity compensation tracks q even while the command is held.
  applyCommand(tau_d_);
}

Status SimArm::read(hal::ArmState& state) noexcept {
  if (Status s = life_.requireRunning(); !s) return s;
  if (!world_.healthy()) {
    life_.fault();
    return Status{StatusCode::kFault, "simulation blew up"};
  }
  const ArmTruth& t = world_.armTruth(arm_);
  const NoiseConfig& n = world_.config().arms[static_cast<std::size_t>(arm_)].noise;
  auto noisy = [&](const auto& v, double sd) {
    auto out = v;
    if (sd > 0.0)
      for (int k = 0; k < out.size(); ++k) out(k) += sd * normal_(rng_);
    return out;
  };
  state.q = noisy(t.q, n.q);
  state.dq = noisy(t.dq, n.dq);
  state.tau_J = noisy(t.tau_applied, n.tau);
  state.tau_ext_hat = noisy(t.tau_ext, n.tau);
  state.F_ext_hand.head<3>() = noisy(Vector3(t.F_ext_hand.head<3>()), n.torque);
  state.F_ext_hand.tail<3>() = noisy(Vector3(t.F_ext_hand.tail<3>()), n.force);
  state.mode = hal::RobotMode::kMove;
  state.time_ns =
      world_.steps() * static_cast<std::uint64_t>(std::llround(world_.config().dt * 1e9));
  if (last_step_read_ != world_.steps()) {
    ++sequence_;
    last_step_read_ = world_.steps();
  }
  state.sequence = sequence_;
  state.control_command_success_rate = window_ok_ / 100.0;
  state.missed_cycles = missed_;
  state.tau_saturated_mask = saturated_mask_;
  return Status::Ok();
}

}  // namespace bimanual::sim
