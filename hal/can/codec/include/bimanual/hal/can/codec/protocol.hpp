// The project's CAN FD protocol (docs/can_protocol.md is the specification; keep both in step).
//
// One device per bus (an arm on can0/can1, a haptic device on its own bus). Every message is a
// 64-byte CAN FD frame with BRS, an 11-bit identifier = message base + node id (0..15), and the
// layout
//   bytes 0..1  sequence (u16, little endian; per message stream, wraps)
//   byte  2     protocol version (kProtocolVersion)
//   byte  3     mode (message specific enum)
//   bytes 4..59 payload (little-endian fixed point, unused bytes reserved = 0)
//   bytes 60..63 CRC-32C over (identifier as u32 LE) ++ bytes 0..59, stored little endian.
//
// Codecs are pure: no I/O, no allocation, no exceptions. Decoders validate length, FD flag,
// identifier, version, checksum, mode, reserved bytes and every value's range, and return a
// status; on any failure the output message is left untouched, so a bad frame is never used.
#pragma once

#include <array>
#include <cstdint>

#include "bimanual/hal/arm.hpp"
#include "bimanual/hal/can/codec/frame.hpp"

namespace bimanual::hal::can {

inline constexpr std::uint8_t kProtocolVersion = 1;
inline constexpr std::uint8_t kFrameLength = 64;
inline constexpr std::uint8_t kCrcOffset = 60;
inline constexpr std::uint8_t kMaxNodeId = 15;

// Identifier bases (lower id = higher arbitration priority: commands win over state).
inline constexpr std::uint32_t kArmCommandBase = 0x100;
inline constexpr std::uint32_t kArmStateKinematicsBase = 0x110;  // "state A": q, dq
inline constexpr std::uint32_t kArmStateDynamicsBase = 0x120;    // "state B": tau_J, wrench, status
inline constexpr std::uint32_t kHapticCommandBase = 0x200;
inline constexpr std::uint32_t kHapticStateBase = 0x210;

enum class MessageKind : std::uint8_t {
  kUnknown,
  kArmCommand,
  kArmStateKinematics,
  kArmStateDynamics,
  kHapticCommand,
  kHapticState,
};
const char* toString(MessageKind kind) noexcept;
// Classifies an identifier (11-bit, no flags) and extracts the node id; kUnknown otherwise.
MessageKind classifyId(std::uint32_t id, std::uint8_t* node = nullptr) noexcept;

constexpr std::uint32_t armCommandId(std::uint8_t node) noexcept { return kArmCommandBase + node; }
constexpr std::uint32_t armStateKinematicsId(std::uint8_t node) noexcept {
  return kArmStateKinematicsBase + node;
}
constexpr std::uint32_t armStateDynamicsId(std::uint8_t node) noexcept {
  return kArmStateDynamicsBase + node;
}
constexpr std::uint32_t hapticCommandId(std::uint8_t node) noexcept {
  return kHapticCommandBase + node;
}
constexpr std::uint32_t hapticStateId(std::uint8_t node) noexcept {
  return kHapticStateBase + node;
}

// ---- Fixed-point scales (SI value = raw * scale) and protocol ranges (|value| <= range). ----
// Ranges are wider than the Panda / sigma.7 limits: a value outside them is corruption, not a
// limit breach (the firmware checks the physical limits).
namespace scale {
inline constexpr double kJointPosition = 1e-6;             // rad, int32
inline constexpr double kJointVelocity = 1e-6;             // rad/s, int32
inline constexpr double kJointTorque = 1e-4;               // N*m, int32 (measured and commanded)
inline constexpr double kWrenchForce = 1e-4;               // N, int32
inline constexpr double kWrenchTorque = 1e-4;              // N*m, int32
inline constexpr double kHapticPosition = 1e-6;            // m, int32
inline constexpr double kQuaternion = 1.0 / 1073741824.0;  // Q1.30, int32
inline constexpr double kHapticLinVel = 1e-4;              // m/s, int16
inline constexpr double kHapticAngVel = 1e-3;              // rad/s, int16
inline constexpr double kGripperAngle = 1e-6;              // rad, int32
inline constexpr double kGripperVel = 1e-3;                // rad/s, int16
inline constexpr double kHapticForce = 1e-5;               // N, int32
inline constexpr double kHapticTorque = 1e-6;              // N*m, int32
inline constexpr double kGripperForce = 1e-5;              // N, int32
}  // namespace scale
namespace range {
inline constexpr double kJointPosition = 6.2832;  // 2*pi; Panda |q| <= 3.7525
inline constexpr double kJointVelocity = 10.0;    // Panda |dq| <= 2.61
inline constexpr double kJointTorque = 200.0;     // Panda |tau| <= 87
inline constexpr double kWrenchForce = 2000.0;
inline constexpr double kWrenchTorque = 500.0;
inline constexpr double kHapticPosition = 1.0;  // sigma.7 workspace radius ~0.1 m
inline constexpr double kQuaternionNormTol = 1e-3;
inline constexpr double kHapticLinVel = 3.0;     // int16 limit 3.2767
inline constexpr double kHapticAngVel = 30.0;    // int16 limit 32.767
inline constexpr double kGripperAngle = 3.1416;  // sigma.7 gripper <= 30 deg
inline constexpr double kGripperVel = 30.0;
inline constexpr double kHapticForce = 100.0;  // sigma.7 ~20 N
inline constexpr double kHapticTorque = 5.0;   // sigma.7 ~0.4 N*m
inline constexpr double kGripperForce = 50.0;  // sigma.7 +-8 N
}  // namespace range

enum class CodecStatus : std::uint8_t {
  kOk = 0,
  kBadLength,        // not a 64-byte frame
  kNotFd,            // classic CAN frame, or an error/RTR/extended frame
  kBadId,            // identifier is not the expected message/node
  kBadVersion,       // protocol version byte differs
  kBadChecksum,      // CRC-32C mismatch
  kBadMode,          // mode byte not a known value
  kReservedNotZero,  // a reserved byte or flag bit is set
  kOutOfRange,       // a decoded value is outside the protocol range
  kInvalidInput,     // encode: a value is NaN/Inf or outside the protocol range
};
const char* toString(CodecStatus status) noexcept;

// ---- Messages (SI units, the protocol's view; drivers map them to the HAL types). ----
enum class ArmCommandMode : std::uint8_t {
  kIdle = 0,    // no torque; drive holds with its brakes/damping as configured on the device
  kTorque = 1,  // apply tau (gravity is NOT compensated by a CAN joint drive)
  kHold = 2,    // device-side damped hold (tau ignored)
};
enum class ArmDeviceMode : std::uint8_t { kIdle = 0, kTorque = 1, kHold = 2, kFault = 3 };
enum ArmStatusBits : std::uint16_t {
  kArmStatusFault = 1u << 0,            // device fault latched on the drive
  kArmStatusTorqueClamped = 1u << 1,    // the drive clamped a commanded torque
  kArmStatusCommandTimeout = 1u << 2,   // the drive's watchdog saw no valid command in time
  kArmStatusJointLimit = 1u << 3,       // a joint is at/over its position limit
  kArmStatusCommandRejected = 1u << 4,  // the drive rejected a command frame (crc/seq/range)
  kArmStatusDefinedMask = 0x001F,
};

// The arm frames' layout (docs/can_protocol.md §3: bytes 4..31 = 7 x i32) is the wire format's own:
// the HAL's joint count must fit it.
static_assert(hal::kArmJoints == 7, "the CAN FD arm frames carry exactly 7 joints");

struct ArmCommandMsg {
  std::uint16_t sequence = 0;
  ArmCommandMode mode = ArmCommandMode::kIdle;
  std::array<double, hal::kArmJoints>
      tau{};  // desired joint torque, N*m, motor side positive = joint positive
};
struct ArmStateKinematicsMsg {
  std::uint16_t sequence = 0;
  ArmDeviceMode mode = ArmDeviceMode::kIdle;
  std::array<double, hal::kArmJoints> q{};
  std::array<double, hal::kArmJoints> dq{};
};
struct ArmStateDynamicsMsg {
  std::uint16_t sequence = 0;  // equal to the matching kinematics frame's sequence
  ArmDeviceMode mode = ArmDeviceMode::kIdle;
  std::array<double, hal::kArmJoints> tau_J{};  // measured joint torque, N*m
  std::array<double, 6> wrench_F{};             // external wrench at the flange [torque; force]
  std::uint16_t command_sequence_echo = 0;      // sequence of the last command the drive accepted
  std::uint16_t status = 0;                     // ArmStatusBits
};

enum class HapticCommandMode : std::uint8_t {
  kIdle = 0,   // no force
  kForce = 1,  // render force/torque/grip
  kBrake = 2,  // electromagnetic brakes
};
enum class HapticDeviceMode : std::uint8_t { kIdle = 0, kForce = 1, kBrake = 2, kFault = 3 };
enum HapticStatusBits : std::uint16_t {
  kHapticStatusFault = 1u << 0,
  kHapticStatusForceClamped = 1u << 1,
  kHapticStatusCommandTimeout = 1u << 2,
  kHapticStatusCommandRejected = 1u << 3,
  kHapticStatusDefinedMask = 0x000F,
};
inline constexpr std::uint16_t kHapticButtonsDefinedMask = 0x00FF;  // up to 8 buttons

struct HapticCommandMsg {
  std::uint16_t sequence = 0;
  HapticCommandMode mode = HapticCommandMode::kIdle;
  std::array<double, 3> force{};   // N, device base frame
  std::array<double, 3> torque{};  // N*m, device base frame
  double gripper_force = 0.0;      // N, positive closes
};
struct HapticStateMsg {
  std::uint16_t sequence = 0;
  HapticDeviceMode mode = HapticDeviceMode::kIdle;
  std::array<double, 3> position{};                      // m, device base frame
  std::array<double, 4> quaternion{1.0, 0.0, 0.0, 0.0};  // w, x, y, z (unit)
  std::array<double, 3> linear_velocity{};               // m/s
  std::array<double, 3> angular_velocity{};              // rad/s
  double gripper_angle = 0.0;                            // rad
  double gripper_velocity = 0.0;                         // rad/s
  std::uint16_t buttons = 0;                             // bit i = button i pressed
  std::uint16_t status = 0;                              // HapticStatusBits
  std::uint16_t command_sequence_echo = 0;
};

// Encoders fill `out` (id, len 64, FD|BRS, payload, CRC) or return kInvalidInput and leave it.
CodecStatus encode(const ArmCommandMsg& msg, std::uint8_t node, CanFrame& out) noexcept;
CodecStatus encode(const ArmStateKinematicsMsg& msg, std::uint8_t node, CanFrame& out) noexcept;
CodecStatus encode(const ArmStateDynamicsMsg& msg, std::uint8_t node, CanFrame& out) noexcept;
CodecStatus encode(const HapticCommandMsg& msg, std::uint8_t node, CanFrame& out) noexcept;
CodecStatus encode(const HapticStateMsg& msg, std::uint8_t node, CanFrame& out) noexcept;

// Decoders: `out` is written only when the result is kOk.
CodecStatus decode(const CanFrame& frame, std::uint8_t node, ArmCommandMsg& out) noexcept;
CodecStatus decode(const CanFrame& frame, std::uint8_t node, ArmStateKinematicsMsg& out) noexcept;
CodecStatus decode(const CanFrame& frame, std::uint8_t node, ArmStateDynamicsMsg& out) noexcept;
CodecStatus decode(const CanFrame& frame, std::uint8_t node, HapticCommandMsg& out) noexcept;
CodecStatus decode(const CanFrame& frame, std::uint8_t node, HapticStateMsg& out) noexcept;

// Recomputes and stores the CRC of a frame (used by encoders, and by tests and fuzzers that forge).
void sealFrame(CanFrame& frame) noexcept;
bool checksumOk(const CanFrame& frame) noexcept;

// ---- Sequence numbers: u16, wrap around; "newer" means within half the ring ahead. ----
enum class SequenceVerdict : std::uint8_t { kNext, kGap, kDuplicate, kOld };
struct SequenceCheck {
  SequenceVerdict verdict = SequenceVerdict::kNext;
  std::uint16_t missing = 0;  // frames skipped (kGap)
  constexpr bool accept() const noexcept {
    return verdict == SequenceVerdict::kNext || verdict == SequenceVerdict::kGap;
  }
};
constexpr SequenceCheck checkSequence(std::uint16_t last, std::uint16_t next) noexcept {
  const auto delta = static_cast<std::uint16_t>(next - last);
  if (delta == 0) return {SequenceVerdict::kDuplicate, 0};
  if (delta >= 0x8000u) return {SequenceVerdict::kOld, 0};
  if (delta == 1) return {SequenceVerdict::kNext, 0};
  return {SequenceVerdict::kGap, static_cast<std::uint16_t>(delta - 1)};
}

}  // namespace bimanual::hal::can
