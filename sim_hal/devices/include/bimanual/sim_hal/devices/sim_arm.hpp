// SimArm: hal::ArmInterface on one arm of a SimWorld.
//
// Per cycle the firmware calls read() (state after the last world step), write() (command for
// the next step), and whoever owns the world calls SimWorld::step() once (SimArm registers a
// step hook with the world for its bookkeeping). A step without a
// write() since the previous step counts as a missed cycle (the last command is held, as FCI
// holds it for a few packets) and lowers control_command_success_rate.
//
// Gravity: with compensatesGravity() (config arms[i].compensates_gravity, default true, FCI-like)
// the sim applies tau_d + G(q) where G comes from the CONTROLLER-SIDE model (SimWorld::
// nominalModel, the URDF without mismatch) at the true q: like the real FCI, whose internal model
// is also not the real robot. The total is saturated to tau_max (bit set in tau_saturated_mask).
// tau_J reports the applied actuator torque (incl. the gravity share) plus noise.
#pragma once

#include <array>
#include <random>

#include "bimanual/control/model/model.hpp"
#include "bimanual/hal/arm.hpp"
#include "bimanual/sim_hal/world/world.hpp"

namespace bimanual::sim {

class SimArm final : public hal::ArmInterface {
 public:
  // `arm` 0 = left, 1 = right. The world must outlive this object.
  SimArm(SimWorld& world, int arm);
  ~SimArm() override;
  SimArm(const SimArm&) = delete;
  SimArm& operator=(const SimArm&) = delete;

  hal::Status open() override;
  hal::Status configure() override;
  hal::Status start() override;
  hal::Status stop() override;

  hal::Status read(hal::ArmState& state) noexcept override;
  hal::Status write(const hal::ArmCommand& command) noexcept override;
  hal::Status reset() noexcept override;

  hal::Lifecycle lifecycle() const noexcept override { return life_.state(); }
  bool compensatesGravity() const noexcept override { return compensates_gravity_; }
  const hal::ArmLimits& limits() const noexcept override { return limits_; }
  const char* name() const noexcept override { return arm_ == 0 ? "sim_left" : "sim_right"; }

  // Step hook (registered with the world): books missed cycles, re-applies gravity at the new q.
  void afterStep() noexcept;

 private:
  void applyCommand(const hal::JointVector& tau_d) noexcept;

  SimWorld& world_;
  int arm_;
  bool compensates_gravity_;
  hal::ArmLimits limits_;
  hal::LifecycleTracker life_;
  model::ArmData data_;
  hal::JointVector tau_d_ = hal::JointVector::Zero();
  bool fresh_command_ = false;
  std::uint64_t missed_ = 0;
  std::array<bool, 100> success_window_{};
  int window_pos_ = 0;
  int window_ok_ = 100;
  std::uint8_t saturated_mask_ = 0;
  std::uint64_t sequence_ = 0;
  std::uint64_t last_step_read_ = ~0ull;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace bimanual::sim
