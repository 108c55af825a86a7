// Force-feedback haptic device, Sigma.7-like (conventions of the Force Dimension SDK DHD/DRD and of
// CHAI3D's cGenericHapticDevice). Backends: the ODE-side simulated device (sim_hal), CAN (hal/can).
//
// Frames and conventions
//  - Device frame D (Force Dimension): origin at the workspace centre, x towards the user, y to
//    the user's right, z up. Position, rotation and velocities are of the handle in D.
//  - rotation is R_D_handle (handle axes in D). angular_velocity is in D's axes.
//  - The force/torque command is what the device applies TO THE USER'S HAND at the handle, in D.
//  - Gravity compensation of the device's own linkage is the device's job (the SDK does it on the
//    host while forces are on); commands exclude it.
//  - Gripper angle 0 = closed, positive = opening (rad); gripper force positive opens.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "bimanual/hal/lifecycle.hpp"
#include "bimanual/hal/status.hpp"

namespace bimanual::hal {

// Device modes (DHD: RESET, IDLE, FORCE, BRAKE; RESET = calibration is a kOther here).
enum class HapticMode : std::uint8_t {
  kOther = 0,  // calibrating / unknown
  kIdle,       // position readable, no current in the motors
  kForce,      // forces applied (the only mode in which a command acts)
  kBrake,      // electromagnetic brake / damping (velocity threshold tripped or forces disabled)
};

constexpr const char* toString(HapticMode m) noexcept {
  switch (m) {
    case HapticMode::kOther:
      return "other";
    case HapticMode::kIdle:
      return "idle";
    case HapticMode::kForce:
      return "force";
    case HapticMode::kBrake:
      return "brake";
  }
  return "unknown";
}

// Button bits of HapticState::buttons (the Sigma.7 has a user button on the handle; a foot pedal
// or clutch often sits on a second input).
inline constexpr std::uint32_t kButtonUser = 1u << 0;
inline constexpr std::uint32_t kButtonClutch = 1u << 1;

struct HapticState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();          // m, handle in D
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();      // R_D_handle
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();   // m/s, in D
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // rad/s, in D's axes
  double gripper_angle = 0.0;                                  // rad, 0 = closed
  double gripper_angular_velocity = 0.0;                       // rad/s
  std::uint32_t buttons = 0;                                   // bitmask, kButton*
  HapticMode mode = HapticMode::kOther;
  std::uint64_t time_ns = 0;        // CLOCK_MONOTONIC (hardware) or simulated time, ns
  std::uint64_t sequence = 0;       // +1 per fresh sample
  std::uint64_t missed_cycles = 0;  // cumulative, since start()
  bool saturated = false;           // the last command was clipped to the limits
};

struct HapticCommand {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // N, on the user's hand, in D
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  // N*m, on the user's hand, in D's axes
  double gripper_force = 0.0;                        // N, positive opens
  // true: request kForce mode and apply the command; false: forces off (the device goes to
  // kIdle, or kBrake if `brake`).
  bool enable = false;
  bool brake = false;          // request the brake (overrides enable)
  std::uint64_t sequence = 0;  // sequence of the HapticState the command was computed from
};

// Rendering limits. Defaults: CHAI3D's conservative Sigma.7 software limits (not datasheet peaks).
// The backend saturates every command to them: force and torque by norm (direction kept), the
// gripper force by magnitude.
struct HapticLimits {
  double max_force = 12.0;                        // N
  double max_torque = 0.2;                        // N*m
  double max_gripper_force = 8.0;                 // N
  double workspace_radius = 0.075;                // m
  double gripper_max_angle = 0.5235987755982988;  // rad (30 deg)
  double max_linear_stiffness = 4000.0;           // N/m, what a renderer may command stably
  double max_linear_damping = 30.0;               // N*s/m
};

// Saturates `c` in place to `limits`; returns true if anything was clipped. Non-finite values
// are not handled here (backends reject them first).
inline bool saturate(HapticCommand& c, const HapticLimits& limits) noexcept {
  bool clipped = false;
  const double fn = c.force.norm();
  if (fn > limits.max_force) {
    c.force *= limits.max_force / fn;
    clipped = true;
  }
  const double tn = c.torque.norm();
  if (tn > limits.max_torque) {
    c.torque *= limits.max_torque / tn;
    clipped = true;
  }
  if (c.gripper_force > limits.max_gripper_force) {
    c.gripper_force = limits.max_gripper_force;
    clipped = true;
  } else if (c.gripper_force < -limits.max_gripper_force) {
    c.gripper_force = -limits.max_gripper_force;
    clipped = true;
  }
  return clipped;
}

// The device boundary. Lifecycle and real-time rules: see lifecycle.hpp.
class HapticInterface {
 public:
  virtual ~HapticInterface() = default;

  // --- outside the real-time loop ---
  virtual Status open() = 0;
  virtual Status configure() = 0;
  virtual Status start() = 0;
  virtual Status stop() = 0;

  // --- real-time safe ---
  // Same return codes as ArmInterface::read.
  virtual Status read(HapticState& state) noexcept = 0;
  // kInvalidArgument for NaN/Inf (not applied: forces off); otherwise saturated to limits().
  virtual Status write(const HapticCommand& command) noexcept = 0;
  virtual Status reset() noexcept = 0;

  // --- declared properties ---
  virtual Lifecycle lifecycle() const noexcept = 0;
  virtual const HapticLimits& limits() const noexcept = 0;
  virtual const char* name() const noexcept = 0;
};

}  // namespace bimanual::hal
