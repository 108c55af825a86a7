// The DEVICE side of the protocol: what an arm drive or a haptic device on the far end of the bus
// does. Used by the emulator (host_tools/can_emulator): its trivial plants, and its ODE plant mode
// (can_ode_plant.cpp implements ArmPlant / HapticPlant on the sim_hal world and lets the devices
// serve the bus).
//
// The devices are reactive: each valid, in-order command frame advances the plant by one period
// and is answered by the state frame(s) of that cycle. Invalid, duplicate or old commands are
// counted and ignored (the state then reports kArmStatusCommandRejected).
//
// Deferred replies (setDeferredReply): for several devices served by ONE plant stepped in
// lockstep (the ODE world with both arms and both haptic devices), poll() accepts at most one
// command and leaves later frames queued, the plant's step() only takes the command, and the
// owner calls reply() once it has advanced the shared world; until then poll() reads nothing.
#pragma once

#include <array>
#include <cstdint>

#include "bimanual/hal/can/codec/protocol.hpp"
#include "bimanual/hal/can/transport/transport.hpp"

namespace bimanual::hal::can {

class ArmPlant {
 public:
  virtual ~ArmPlant() = default;
  // Advance by dt under `cmd` (mode and torques already validated).
  virtual void step(const ArmCommandMsg& cmd, double dt) noexcept = 0;
  // Current measured state (sequence and echo are filled by the device).
  virtual void measure(ArmStateKinematicsMsg& kin, ArmStateDynamicsMsg& dyn) const noexcept = 0;
};

class HapticPlant {
 public:
  virtual ~HapticPlant() = default;
  virtual void step(const HapticCommandMsg& cmd, double dt) noexcept = 0;
  virtual void measure(HapticStateMsg& state) const noexcept = 0;
};

// Trivial arm plant: per joint a double integrator I*ddq = tau - b*dq (no gravity, no coupling);
// kHold applies a strong damping, kIdle holds still (brakes). q stays inside the protocol range.
class DoubleIntegratorArm final : public ArmPlant {
 public:
  DoubleIntegratorArm();
  void step(const ArmCommandMsg& cmd, double dt) noexcept override;
  void measure(ArmStateKinematicsMsg& kin, ArmStateDynamicsMsg& dyn) const noexcept override;
  std::array<double, hal::kArmJoints> inertia{};  // kg*m^2
  std::array<double, hal::kArmJoints> damping{};  // N*m*s/rad
  std::array<double, hal::kArmJoints> q{}, dq{}, tau{};
  ArmDeviceMode mode = ArmDeviceMode::kIdle;
};

// Trivial haptic plant: a 1 kg point handle with damping, pushed by the commanded force; the
// orientation is a constant unit quaternion slowly yawing, the gripper integrates its force.
class PointMassHaptic final : public HapticPlant {
 public:
  void step(const HapticCommandMsg& cmd, double dt) noexcept override;
  void measure(HapticStateMsg& state) const noexcept override;
  std::array<double, 3> p{}, v{};
  double yaw = 0.0, gripper = 0.1, gripper_vel = 0.0;
  std::uint16_t buttons = 0;
  HapticDeviceMode mode = HapticDeviceMode::kIdle;
};

struct DeviceCounters {
  std::uint64_t commands_accepted = 0;
  std::uint64_t commands_rejected = 0;  // codec failures (crc, length, range, ...)
  std::uint64_t commands_out_of_order = 0;
  std::uint64_t commands_lost = 0;  // sequence gaps
  std::uint64_t states_sent = 0;    // state cycles (1 or 2 frames each)
  std::uint64_t tx_failures = 0;
  std::uint64_t foreign_frames = 0;
};

class ArmDevice {
 public:
  ArmDevice(CanTransport& transport, ArmPlant& plant, std::uint8_t node, double dt = 1e-3) noexcept;
  // Handles every pending frame; returns the number of cycles served.
  int poll() noexcept;
  void setDeferredReply(bool deferred) noexcept { deferred_ = deferred; }
  bool replyPending() const noexcept { return reply_pending_; }
  void reply() noexcept;  // sends the state of the pending cycle (deferred mode)
  const DeviceCounters& counters() const noexcept { return counters_; }
  std::uint16_t stateSequence() const noexcept { return state_seq_; }

 private:
  void serve(const ArmCommandMsg& cmd) noexcept;
  void sendState(std::uint16_t echo) noexcept;
  CanTransport& transport_;
  ArmPlant& plant_;
  std::uint8_t node_;
  double dt_;
  bool have_cmd_ = false;
  std::uint16_t last_cmd_ = 0;
  std::uint16_t state_seq_ = 0;
  bool rejected_since_last_ = false;
  bool deferred_ = false, reply_pending_ = false;
  std::uint16_t pending_echo_ = 0;
  DeviceCounters counters_{};
};

class HapticDevice {
 public:
  HapticDevice(CanTransport& transport, HapticPlant& plant, std::uint8_t node,
               double dt = 1e-3) noexcept;
  int poll() noexcept;
  void setDeferredReply(bool deferred) noexcept { deferred_ = deferred; }
  bool replyPending() const noexcept { return reply_pending_; }
  void reply() noexcept;
  const DeviceCounters& counters() const noexcept { return counters_; }

 private:
  void sendState(std::uint16_t echo) noexcept;
  CanTransport& transport_;
  HapticPlant& plant_;
  std::uint8_t node_;
  double dt_;
  bool have_cmd_ = false;
  std::uint16_t last_cmd_ = 0;
  std::uint16_t state_seq_ = 0;
  bool rejected_since_last_ = false;
  bool deferred_ = false, reply_pending_ = false;
  std::uint16_t pending_echo_ = 0;
  DeviceCounters counters_{};
};

}  // namespace bimanual::hal::can
