// Dynamics of a simulated Sigma.7 handle held by the operator's hand. The handle is a point mass
// with a rotational wrist and a gripper; the hand is a spring-damper pulling it towards the
// scripted hand pose. The device's rendered force acts on the handle, so force feedback moves the
// device against the hand spring the way it pushes a real operator's hand. The linkage's gravity
// is compensated (as the SDK does), so gravity is not modelled. Semi-implicit Euler; all
// real-time safe.
#pragma once

#include <Eigen/Core>

#include "bimanual/hal/haptic.hpp"
#include "bimanual/sim_hal/world/config.hpp"
#include "bimanual/sim_hal/world/script.hpp"

namespace bimanual::sim {

class HapticDeviceSim {
 public:
  struct State {
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    Eigen::Vector3d w = Eigen::Vector3d::Zero();
    double g = 0.0, gdot = 0.0;
  };

  explicit HapticDeviceSim(const HapticSimConfig& config = {}) : cfg_(config) {}

  // Command the backend accepted (already saturated); mode follows enable/brake.
  void setCommand(const hal::HapticCommand& c) noexcept {
    cmd_ = c;
    mode_ = c.brake ? hal::HapticMode::kBrake
                    : (c.enable ? hal::HapticMode::kForce : hal::HapticMode::kIdle);
  }
  void setMode(hal::HapticMode m) noexcept { mode_ = m; }
  hal::HapticMode mode() const noexcept { return mode_; }

  // Advances by dt with the operator's hand at `hand`.
  void step(double dt, const HandSample& hand) noexcept;

  void reset(const HandPose& pose) noexcept {
    s_ = State{};
    s_.x = pose.position;
    s_.R = pose.rotation;
    s_.g = pose.gripper;
  }
  const State& state() const noexcept { return s_; }
  std::uint32_t buttons() const noexcept { return buttons_; }
  // Force the hand spring exerts on the handle (N, in D), for tests.
  const Eigen::Vector3d& handForce() const noexcept { return hand_force_; }
  const HapticSimConfig& config() const noexcept { return cfg_; }

 private:
  HapticSimConfig cfg_;
  State s_;
  hal::HapticCommand cmd_;
  hal::HapticMode mode_ = hal::HapticMode::kIdle;
  std::uint32_t buttons_ = 0;
  Eigen::Vector3d hand_force_ = Eigen::Vector3d::Zero();
};

}  // namespace bimanual::sim
