// Operator interface of §III-A (eq. 6): two haptic devices -> hand or object targets, plus the
// force feedback rendered on the devices. Plain value structs in, plain value structs out: control
// knows no device (the firmware copies the HAL's sigma.7 readings into DeviceInput).
//
// Displacement of a device: Delta = [log(R_dev R_nom^T); p_dev - p_nom], in the device base axes,
// turned into world axes by the mapping's R_W_dev. Per part (rotation, translation):
//   pose mode : X_target = X_ref (+) s Delta_W                     (eq. 6, first line; s = scale)
//   twist mode: X_ref <- X_ref (+) r Delta_W dt, X_target = X_ref  (eq. 6, second line; r = rate,
//                                                                   1/s)
// "(+)" is lie::applyIncrement (R <- exp(w) R, p <- p + v). Hybrid: rotation and translation can
// use different modes (e.g. pose for rotation, twist for translation). No jumps, by re-anchoring
// X_ref so that the current target is unchanged:
//  - clutch held: the target freezes and X_ref follows the device; releasing continues from there;
//  - switching a part's command mode, or the operation mode (independent <-> bimanual).
// Sources mix by "the latest wins": a station's target (an object target in bimanual mode, a hand
// target in teleop) replaces the current target, and the device that drives it re-anchors on it,
// so its displacement continues from the new target; the device's next motion moves on from there.
// Twist mode has a dead band (DeviceMapping::dead_band_*): a handle at rest within it, where no
// real device rests exactly at its centre, commands no motion; beyond it the whole displacement
// counts.
// Operation modes: independent (device 0 -> left hand, device 1 -> right hand) and bimanual (the
// configured device -> the object's CoM target; the hand targets follow it with the grasp offsets
// captured at the switch; the other device is held re-anchored to its hand so that switching back
// does not jump).
// Force feedback (device base axes): a workspace-centring spring-damper towards the nominal pose,
// plus a spring on (SEIKO's adapted pose - the operator's commanded pose) of the controlled body,
// so the operator feels where the robot's limits cut the command; saturated to the device limits
// (norm of force <= 12 N, of torque <= 0.2 N*m, |gripper| <= 8 N: CHAI3D's sigma.7 values).
#pragma once

#include <array>
#include <cstdint>

#include "bimanual/control/math/lie.hpp"

namespace bimanual::op {

// What reset() returns (the real-time status shape: a code, ok(), toString() in words).
// clang-format off: clang-format 14 breaks an enum that carries an attribute
enum class [[nodiscard]] Status : std::uint8_t{
    kOk = 0,
    kNonFiniteTarget,  // a hand target to anchor on has a NaN/Inf entry
    kNonFiniteDevice,  // a device reading to anchor on has a NaN/Inf entry
};
// clang-format on
constexpr bool ok(Status status) noexcept { return status == Status::kOk; }
constexpr const char* toString(Status status) noexcept {
  switch (status) {
    case Status::kOk:
      return "ok";
    case Status::kNonFiniteTarget:
      return "operator: a hand target to anchor on is not finite";
    case Status::kNonFiniteDevice:
      return "operator: a device reading to anchor on is not finite";
  }
  return "unknown";
}

enum class CommandMode : std::uint8_t { kPose, kTwist };
enum class OperationMode : std::uint8_t { kIndependent, kBimanual };

struct DeviceInput {
  SE3 X_base_dev;                   // handle pose in the device base frame
  Vector6 twist = Vector6::Zero();  // [omega; v] of the handle, base axes (for damping)
  double gripper = 0.0;             // gripper opening (device units, rad or m)
  bool clutch = false;              // held: targets freeze, device re-indexes
};

struct DeviceMapping {
  SE3 X_base_nominal;                              // workspace centre (displacement origin)
  Matrix3 R_W_base = Matrix3::Identity();          // device base axes -> world axes
  double scale_angular = 1.0, scale_linear = 1.0;  // pose mode
  double rate_angular = 1.0, rate_linear = 2.0;    // twist mode, 1/s
  // Twist mode: displacements within these command nothing (a handle at rest off its centre).
  double dead_band_angular = 0.01, dead_band_linear = 0.001;  // rad, m
  CommandMode rotation = CommandMode::kPose, translation = CommandMode::kPose;
};

// One device's command (pose/twist per part, clutch).
class DeviceCommand {
 public:
  void init(const DeviceMapping& mapping, const SE3& X_W_target, const DeviceInput& now);
  // Makes the current target `X_W_target` without moving it on the next step.
  void reanchor(const SE3& X_W_target, const DeviceInput& now);
  void setModes(CommandMode rotation, CommandMode translation, const DeviceInput& now);
  const SE3& step(const DeviceInput& in, double dt);
  const SE3& target() const { return target_; }
  const DeviceMapping& mapping() const { return mapping_; }
  Vector6 displacementW(const DeviceInput& in) const;  // Delta in world axes, unscaled

 private:
  DeviceMapping mapping_;
  SE3 ref_, target_;
};

struct FeedbackConfig {
  // Centring spring-damper, per part, used where the part is in twist mode (pose-mode parts get
  // the *_pose gains, default 0: a spring would fight the operator's absolute command).
  double centring_linear = 200.0, centring_angular = 0.5;  // N/m, N*m/rad
  double centring_linear_pose = 0.0, centring_angular_pose = 0.0;
  double damping_linear = 5.0, damping_angular = 0.01;           // N*s/m, N*m*s/rad
  double limit_linear = 100.0, limit_angular = 1.0;              // N/m, N*m/rad, on the gap
  double gripper_centring = 0.0, gripper_rest = 0.0;             // N per unit, rest opening
  double max_force = 12.0, max_torque = 0.2, max_gripper = 8.0;  // sigma.7 (CHAI3D)
  // Devices behind a network: the round trip T (s) from a device state to the force computed from
  // it reaching the handle. A spring k rendered from a state T old injects energy (near ω = π/T
  // its damping term even turns negative); configure() scales the springs and dampers of each part
  // by min(1, budget / (k_total T + b)) so that k_total T + b stays within the damping the
  // operator's hand and the device provide (the budget, N*s/m and N*m*s/rad). 0 = devices on this
  // computer.
  double round_trip_delay = 0.0;
  double delay_damping_budget_linear = 10.0, delay_damping_budget_angular = 0.015;
};

// The gains FeedbackConfig::round_trip_delay leaves (the rule above); the identity when it is 0.
FeedbackConfig delayScaledFeedback(const FeedbackConfig& f);

struct OperatorConfig {
  std::array<DeviceMapping, 2> device;
  int bimanual_device = 1;  // which device moves the object in bimanual mode
  FeedbackConfig feedback;
  double dt = 1e-3;
};

struct OperatorTargets {
  SE3 X_W_L, X_W_R, X_W_O;  // commanded hand and object targets
  OperationMode mode = OperationMode::kIndependent;
};

struct RobotFeedback {  // what SEIKO made of the commands
  SE3 X_W_O_adapted;
  std::array<SE3, 2> X_W_hand_adapted;
};

struct DeviceForce {
  Vector3 force = Vector3::Zero(), torque = Vector3::Zero();  // device base axes
  double gripper = 0.0;
  bool saturated = false;
};

class OperatorInterface {
 public:
  // Init-time: takes the mapping and the feedback gains (scaled for round_trip_delay). Throws
  // std::runtime_error naming the bad field.
  void configure(const OperatorConfig& config);
  // Real-time (boot, mode switches, station hand targets): independent mode, each device anchored
  // on its hand target with the configured command modes, so that nothing jumps. On a non-finite
  // target or device reading nothing changes and the status says which.
  Status reset(const SE3& X_W_L, const SE3& X_W_R, const std::array<DeviceInput, 2>& now) noexcept;
  // Switches operation mode without moving any target. X_W_O_now: the object's pose now (its CoM),
  // which becomes the object target and fixes the grasp offsets.
  void setOperationMode(OperationMode mode, const SE3& X_W_O_now,
                        const std::array<DeviceInput, 2>& now);
  void setCommandModes(int device, CommandMode rotation, CommandMode translation,
                       const std::array<DeviceInput, 2>& now);
  // A station's object target in bimanual mode (ignored otherwise): it becomes the object target
  // and the bimanual device re-anchors on it, so the device goes on from there (no jump back).
  void setObjectTarget(const SE3& X_W_O, const std::array<DeviceInput, 2>& now);
  // One cycle: new targets and device forces.
  void step(const std::array<DeviceInput, 2>& in, const RobotFeedback& robot, OperatorTargets& out,
            std::array<DeviceForce, 2>& forces);

  OperationMode mode() const { return mode_; }
  const DeviceMapping& mapping(int device) const { return cmd_[device == 0 ? 0 : 1].mapping(); }
  const OperatorTargets& targets() const { return targets_; }

 private:
  DeviceForce feedback(int device, const DeviceInput& in, const SE3& X_W_commanded,
                       const SE3& X_W_adapted) const;

  OperatorConfig config_;
  std::array<DeviceCommand, 2> cmd_;
  OperationMode mode_ = OperationMode::kIndependent;
  SE3 X_O_L_, X_O_R_;  // grasp offsets (bimanual)
  OperatorTargets targets_;
};

}  // namespace bimanual::op
