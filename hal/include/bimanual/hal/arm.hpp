// Torque-controlled 7-joint arm, in the spirit of the Franka Control Interface / libfranka
// (read a RobotState, write Torques, once per 1 ms cycle). Backends: the ODE simulation
// (sim_hal), CAN joint drives (hal/can), a real FCI robot.
//
// Conventions
//  - Joint order panda_joint1..7; units SI (rad, rad/s, N*m).
//  - Hand frame H = the URDF frame `panda_pad_contact` (centre of the pad's contact surface, z out
//    of the pad into the held object; the paper's L / R frame).
//  - Wrenches are [torque; force] (project convention, spatial.hpp), NOT libfranka's
//    [force; torque].
//
// Gravity: a backend declares compensatesGravity(). If true (FCI-like, and the simulation when
// configured so) the device itself adds G(q) to the commanded torque, so ArmCommand::tau_d must
// EXCLUDE gravity. If false (a CAN joint drive) the device applies tau_d as is, so the controller
// must INCLUDE G(q). The controller adds G(q) exactly when compensatesGravity() is false.
// Likewise tau_J (measured) always is the total joint torque the actuators produce, including the
// gravity share the device added (as libfranka's tau_J).
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "bimanual/hal/lifecycle.hpp"
#include "bimanual/hal/status.hpp"

namespace bimanual::hal {

// The project's one joint count (every joint-sized array and loop uses it) and arm count.
inline constexpr int kArmJoints = 7;
inline constexpr int kArmCount = 2;  // arms: index 0 = left, 1 = right
using JointVector = Eigen::Matrix<double, kArmJoints, 1>;
using WrenchVector = Eigen::Matrix<double, 6, 1>;  // [torque; force]

// Operating mode of the robot (libfranka's RobotMode, plus the states a bus backend can observe).
enum class RobotMode : std::uint8_t {
  kOther = 0,    // unknown / not reported
  kIdle,         // brakes open, not accepting torque commands yet
  kMove,         // accepting torque commands (the only mode in which write() acts)
  kGuiding,      // hand-guiding (user button pressed)
  kReflex,       // the device stopped itself after a limit/collision reflex
  kUserStopped,  // external enabling device released (emergency stop)
  kAutomaticErrorRecovery,
  kDisconnected,  // backend lost the device (stale state)
};

constexpr const char* toString(RobotMode m) noexcept {
  switch (m) {
    case RobotMode::kOther:
      return "other";
    case RobotMode::kIdle:
      return "idle";
    case RobotMode::kMove:
      return "move";
    case RobotMode::kGuiding:
      return "guiding";
    case RobotMode::kReflex:
      return "reflex";
    case RobotMode::kUserStopped:
      return "user_stopped";
    case RobotMode::kAutomaticErrorRecovery:
      return "automatic_error_recovery";
    case RobotMode::kDisconnected:
      return "disconnected";
  }
  return "unknown";
}

// One measured state sample, produced by read().
struct ArmState {
  JointVector q = JointVector::Zero();   // rad, measured joint positions
  JointVector dq = JointVector::Zero();  // rad/s, measured joint velocities
  // N*m, measured link-side joint torque: what the actuators actually apply (incl. gravity share
  // added by a gravity-compensating backend), like libfranka's tau_J.
  JointVector tau_J = JointVector::Zero();
  // N*m, estimated external joint torque (the environment's effect on the joints), sign as
  // the model's generalized external force: M ddq + C dq + G = tau + tau_ext_hat.
  JointVector tau_ext_hat = JointVector::Zero();
  // Estimated external wrench at the hand frame H (like libfranka's O_F_ext_hat_K, but different
  // frame and order): the wrench the ENVIRONMENT EXERTS ON THE ROBOT, [torque (N*m); force (N)],
  // about H's origin, in H's axes. Pushing the pad into an object gives force_z < 0 (H's z points
  // out of the pad). It is the model's lambda_H: tau_ext_hat = J_local_H(q)^T F_ext_hand.
  WrenchVector F_ext_hand = WrenchVector::Zero();
  RobotMode mode = RobotMode::kOther;
  // Time stamp of the sample, ns: CLOCK_MONOTONIC for hardware, simulated time for the sim.
  std::uint64_t time_ns = 0;
  // Incremented by one for every new sample; an unchanged value means no fresh data.
  std::uint64_t sequence = 0;
  // Fraction of the last 100 cycles whose command reached the device in time, in [0, 1]
  // (libfranka's control_command_success_rate).
  double control_command_success_rate = 1.0;
  // Cycles lost since start() (no fresh state, or command too late/dropped). Cumulative.
  std::uint64_t missed_cycles = 0;
  // Bit i set when the backend saturated joint i of the last command to tau_max.
  std::uint8_t tau_saturated_mask = 0;
};

// One torque command, consumed by write().
struct ArmCommand {
  // N*m, desired joint torques. EXCLUDES gravity iff the backend compensatesGravity() (then the
  // device applies tau_d + G(q)); otherwise it is applied as is. The backend rejects NaN/Inf
  // (kInvalidArgument, the previous safe command is kept: zero torque added to gravity) and
  // saturates each joint to +-tau_max (reported in ArmState::tau_saturated_mask).
  JointVector tau_d = JointVector::Zero();
  // Sequence number of the ArmState this command was computed from (lets a backend detect a
  // command computed from stale data; libfranka's message_id).
  std::uint64_t sequence = 0;
};

// Static properties of the arm a backend drives.
struct ArmLimits {
  JointVector q_min = JointVector::Constant(-2.8973);  // rad
  JointVector q_max = JointVector::Constant(2.8973);   // rad
  JointVector dq_max = JointVector::Constant(2.175);   // rad/s
  JointVector tau_max = JointVector::Constant(12.0);   // N*m, |tau_d| is saturated to this
  double dtau_max = 1000.0;                            // N*m/s, torque-rate limit per joint
};

// Franka Panda values (FCI docs "Limits for Panda", == robots/panda/panda.urdf).
inline ArmLimits pandaLimits() {
  ArmLimits l;
  l.q_min << -2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973;
  l.q_max << 2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973;
  l.dq_max << 2.1750, 2.1750, 2.1750, 2.1750, 2.6100, 2.6100, 2.6100;
  l.tau_max << 87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0;
  l.dtau_max = 1000.0;
  return l;
}

// The device boundary. Lifecycle and real-time rules: see lifecycle.hpp.
// Implementations configure themselves from a backend-specific config given at construction;
// configure() applies it (may allocate, talk to the device).
class ArmInterface {
 public:
  virtual ~ArmInterface() = default;

  // --- outside the real-time loop (may allocate, block, do I/O) ---
  virtual Status open() = 0;
  virtual Status configure() = 0;
  virtual Status start() = 0;
  virtual Status stop() = 0;

  // --- real-time safe (no allocation, locks, blocking I/O or exceptions) ---
  // Newest state sample. Returns kNotReady before the first sample, kStale / kMissedCycle when the
  // backend could not deliver a fresh sample this cycle (state still holds the last good one),
  // kFault when a fault is latched.
  virtual Status read(ArmState& state) noexcept = 0;
  // Sends one command. Returns kInvalidArgument for NaN/Inf (command not applied), kInvalidState
  // before start(), kFault while a fault is latched (the device holds its safe reaction).
  virtual Status write(const ArmCommand& command) noexcept = 0;
  // Clears a latched fault (explicit operator reset). Ok if nothing was latched.
  virtual Status reset() noexcept = 0;

  // --- declared properties (constant after configure()) ---
  virtual Lifecycle lifecycle() const noexcept = 0;
  // True: the device adds G(q) itself, tau_d excludes gravity (FCI-like). See the file comment.
  virtual bool compensatesGravity() const noexcept = 0;
  virtual const ArmLimits& limits() const noexcept = 0;
  // Static name for logs ("sim_left", "can0", ...). Storage owned by the backend, stable.
  virtual const char* name() const noexcept = 0;
};

}  // namespace bimanual::hal
