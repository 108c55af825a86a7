// SimHaptic: hal::HapticInterface on one simulated Sigma.7 of a SimWorld (device 0 = left hand,
// 1 = right). The device is a mass-spring-damper handle held by the scripted operator's hand
// (HapticDeviceSim); commands are saturated to the limits and act on the handle from the next
// world step. enable=false puts the device in kIdle (no forces), brake=true in kBrake.
// Optional transport delays (HapticSimConfig::command_delay / feedback_delay) stand for a remote
// operator behind a network: read() returns the state of command_delay ago and a written command
// reaches the handle feedback_delay later. The delay lines are fixed rings (no allocation).
#pragma once

#include <array>
#include <random>

#include "bimanual/hal/haptic.hpp"
#include "bimanual/sim_hal/world/world.hpp"

namespace bimanual::sim {

class SimHaptic final : public hal::HapticInterface {
 public:
  SimHaptic(SimWorld& world, int device);
  ~SimHaptic() override;
  SimHaptic(const SimHaptic&) = delete;
  SimHaptic& operator=(const SimHaptic&) = delete;

  hal::Status open() override;
  hal::Status configure() override;
  hal::Status start() override;
  hal::Status stop() override;

  hal::Status read(hal::HapticState& state) noexcept override;
  hal::Status write(const hal::HapticCommand& command) noexcept override;
  hal::Status reset() noexcept override;

  hal::Lifecycle lifecycle() const noexcept override { return life_.state(); }
  const hal::HapticLimits& limits() const noexcept override { return limits_; }
  const char* name() const noexcept override {
    return device_ == 0 ? "sim_sigma7_left" : "sim_sigma7_right";
  }

  void afterStep() noexcept;
  int commandDelaySteps() const noexcept { return command_delay_steps_; }
  int feedbackDelaySteps() const noexcept { return feedback_delay_steps_; }

 private:
  static constexpr int kRing = kMaxHapticDelaySteps + 1;
  void recordState() noexcept;

  SimWorld& world_;
  int device_;
  hal::HapticLimits limits_;
  hal::LifecycleTracker life_;
  bool fresh_command_ = false;
  bool saturated_ = false;
  std::uint64_t missed_ = 0;
  std::uint64_t sequence_ = 0;
  std::uint64_t last_step_read_ = ~0ull;
  int command_delay_steps_ = 0;                   // steps, operator -> robot
  int feedback_delay_steps_ = 0;                  // steps, robot -> operator
  std::array<hal::HapticState, kRing> states_{};  // by world step, mod kRing
  std::array<hal::HapticCommand, kRing> commands_{};
  std::uint64_t first_state_step_ = 0;
};

}  // namespace bimanual::sim
