#include "bimanual/hal/can/codec/protocol.hpp"

#include <cmath>
#include <cstring>

#include "bimanual/hal/can/codec/crc32c.hpp"

namespace bimanual::hal::can {
namespace {

constexpr std::size_t kHeader = 4;

// Little-endian field writer over a 64-byte frame; `ok` turns false on the first bad value and
// the encoder then discards the frame.
class Writer {
 public:
  explicit Writer(std::array<std::uint8_t, kMaxFdPayload>& d) : d_(d) {}
  void u16(std::uint16_t v) {
    d_[pos_++] = static_cast<std::uint8_t>(v & 0xFFu);
    d_[pos_++] = static_cast<std::uint8_t>(v >> 8);
  }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) d_[pos_++] = static_cast<std::uint8_t>((v >> (8 * i)) & 0xFFu);
  }
  void fixed32(double value, double scale, double limit) {
    if (!std::isfinite(value) || std::fabs(value) > limit) {
      ok = false;
      value = 0.0;
    }
    u32(static_cast<std::uint32_t>(static_cast<std::int32_t>(std::nearbyint(value / scale))));
  }
  void fixed16(double value, double scale, double limit) {
    if (!std::isfinite(value) || std::fabs(value) > limit) {
      ok = false;
      value = 0.0;
    }
    u16(static_cast<std::uint16_t>(static_cast<std::int16_t>(std::nearbyint(value / scale))));
  }
  template <std::size_t N>
  void fixed32(const std::array<double, N>& v, double scale, double limit) {
    for (double x : v) fixed32(x, scale, limit);
  }
  template <std::size_t N>
  void fixed16(const std::array<double, N>& v, double scale, double limit) {
    for (double x : v) fixed16(x, scale, limit);
  }
  bool ok = true;

 private:
  std::array<std::uint8_t, kMaxFdPayload>& d_;
  std::size_t pos_ = kHeader;
};

// Little-endian field reader; range failures make `ok` false (the decoder then rejects).
class Reader {
 public:
  explicit Reader(const std::array<std::uint8_t, kMaxFdPayload>& d) : d_(d) {}
  std::uint16_t u16() {
    const auto v = static_cast<std::uint16_t>(d_[pos_] | (d_[pos_ + 1] << 8));
    pos_ += 2;
    return v;
  }
  std::uint32_t u32() {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(d_[pos_++]) << (8 * i);
    return v;
  }
  double fixed32(double scale, double limit) {
    const double v = static_cast<double>(static_cast<std::int32_t>(u32())) * scale;
    if (std::fabs(v) > limit) ok = false;
    return v;
  }
  double fixed16(double scale, double limit) {
    const double v = static_cast<double>(static_cast<std::int16_t>(u16())) * scale;
    if (std::fabs(v) > limit) ok = false;
    return v;
  }
  template <std::size_t N>
  void fixed32(std::array<double, N>& v, double scale, double limit) {
    for (double& x : v) x = fixed32(scale, limit);
  }
  template <std::size_t N>
  void fixed16(std::array<double, N>& v, double scale, double limit) {
    for (double& x : v) x = fixed16(scale, limit);
  }
  // Every byte from here to the CRC must be zero.
  bool reservedZero() const {
    for (std::size_t i = pos_; i < kCrcOffset; ++i)
      if (d_[i] != 0) return false;
    return true;
  }
  bool ok = true;

 private:
  const std::array<std::uint8_t, kMaxFdPayload>& d_;
  std::size_t pos_ = kHeader;
};

std::uint32_t frameCrc(const CanFrame& f) noexcept {
  const std::uint8_t id_bytes[4] = {static_cast<std::uint8_t>(f.id & 0xFFu),
                                    static_cast<std::uint8_t>((f.id >> 8) & 0xFFu),
                                    static_cast<std::uint8_t>((f.id >> 16) & 0xFFu),
                                    static_cast<std::uint8_t>((f.id >> 24) & 0xFFu)};
  std::uint32_t s = crc32cUpdate(kCrc32cInit, id_bytes, sizeof id_bytes);
  s = crc32cUpdate(s, f.data.data(), kCrcOffset);
  return crc32cFinish(s);
}

// Starts a frame: header, zeroed payload (reserved bytes are zero by construction).
CanFrame beginFrame(std::uint32_t id, std::uint16_t seq, std::uint8_t mode) noexcept {
  CanFrame f;
  f.id = id;
  f.len = kFrameLength;
  f.flags = kFlagFd | kFlagBrs;
  f.data[0] = static_cast<std::uint8_t>(seq & 0xFFu);
  f.data[1] = static_cast<std::uint8_t>(seq >> 8);
  f.data[2] = kProtocolVersion;
  f.data[3] = mode;
  return f;
}

CodecStatus finish(Writer& w, CanFrame& f, CanFrame& out) noexcept {
  if (!w.ok) return CodecStatus::kInvalidInput;
  sealFrame(f);
  out = f;
  return CodecStatus::kOk;
}

// Checks shared by every decoder, in the order cheapest first. `max_mode` bounds the mode byte.
CodecStatus checkEnvelope(const CanFrame& f, std::uint32_t expected_id, std::uint8_t node,
                          std::uint8_t max_mode) noexcept {
  if (f.len != kFrameLength) return CodecStatus::kBadLength;
  if (!f.fd() || (f.flags & (kFlagError | kFlagRtr | kFlagExtended)) != 0)
    return CodecStatus::kNotFd;
  if (node > kMaxNodeId || f.id != expected_id) return CodecStatus::kBadId;
  if (!checksumOk(f)) return CodecStatus::kBadChecksum;
  if (f.data[2] != kProtocolVersion) return CodecStatus::kBadVersion;
  if (f.data[3] > max_mode) return CodecStatus::kBadMode;
  return CodecStatus::kOk;
}

std::uint16_t sequenceOf(const CanFrame& f) noexcept {
  return static_cast<std::uint16_t>(f.data[0] | (f.data[1] << 8));
}

CodecStatus rangeVerdict(const Reader& r) noexcept {
  if (!r.ok) return CodecStatus::kOutOfRange;
  if (!r.reservedZero()) return CodecStatus::kReservedNotZero;
  return CodecStatus::kOk;
}

}  // namespace

const char* toString(MessageKind kind) noexcept {
  switch (kind) {
    case MessageKind::kArmCommand:
      return "arm_command";
    case MessageKind::kArmStateKinematics:
      return "arm_state_kinematics";
    case MessageKind::kArmStateDynamics:
      return "arm_state_dynamics";
    case MessageKind::kHapticCommand:
      return "haptic_command";
    case MessageKind::kHapticState:
      return "haptic_state";
    case MessageKind::kUnknown:
      break;
  }
  return "unknown";
}

MessageKind classifyId(std::uint32_t id, std::uint8_t* node) noexcept {
  const std::uint32_t base = id & ~0x00Fu;
  if (node != nullptr) *node = static_cast<std::uint8_t>(id & 0x00Fu);
  switch (base) {
    case kArmCommandBase:
      return MessageKind::kArmCommand;
    case kArmStateKinematicsBase:
      return MessageKind::kArmStateKinematics;
    case kArmStateDynamicsBase:
      return MessageKind::kArmStateDynamics;
    case kHapticCommandBase:
      return MessageKind::kHapticCommand;
    case kHapticStateBase:
      return MessageKind::kHapticState;
    default:
      return MessageKind::kUnknown;
  }
}

const char* toString(CodecStatus status) noexcept {
  switch (status) {
    case CodecStatus::kOk:
      return "ok";
    case CodecStatus::kBadLength:
      return "bad_length";
    case CodecStatus::kNotFd:
      return "not_fd";
    case CodecStatus::kBadId:
      return "bad_id";
    case CodecStatus::kBadVersion:
      return "bad_version";
    case CodecStatus::kBadChecksum:
      return "bad_checksum";
    case CodecStatus::kBadMode:
      return "bad_mode";
    case CodecStatus::kReservedNotZero:
      return "reserved_not_zero";
    case CodecStatus::kOutOfRange:
      return "out_of_range";
    case CodecStatus::kInvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

void sealFrame(CanFrame& frame) noexcept {
  const std::uint32_t crc = frameCrc(frame);
  for (int i = 0; i < 4; ++i)
    frame.data[kCrcOffset + i] = static_cast<std::uint8_t>((crc >> (8 * i)) & 0xFFu);
}

bool checksumOk(const CanFrame& frame) noexcept {
  if (frame.len < kFrameLength) return false;
  std::uint32_t stored = 0;
  for (int i = 0; i < 4; ++i)
    stored |= static_cast<std::uint32_t>(frame.data[kCrcOffset + i]) << (8 * i);
  return stored == frameCrc(frame);
}

// ---------------------------------------------------------------- arm command
CodecStatus encode(const ArmCommandMsg& m, std::uint8_t node, CanFrame& out) noexcept {
  if (node > kMaxNodeId || static_cast<std::uint8_t>(m.mode) > 2) return CodecStatus::kInvalidInput;
  CanFrame f = beginFrame(armCommandId(node), m.sequence, static_cast<std::uint8_t>(m.mode));
  Writer w(f.data);
  w.fixed32(m.tau, scale::kJointTorque, range::kJointTorque);
  return finish(w, f, out);
}

CodecStatus decode(const CanFrame& f, std::uint8_t node, ArmCommandMsg& out) noexcept {
  if (auto s = checkEnvelope(f, armCommandId(node), node, 2); s != CodecStatus::kOk) return s;
  ArmCommandMsg m;
  m.sequence = sequenceOf(f);
  m.mode = static_cast<ArmCommandMode>(f.data[3]);
  Reader r(f.data);
  r.fixed32(m.tau, scale::kJointTorque, range::kJointTorque);
  if (auto s = rangeVerdict(r); s != CodecStatus::kOk) return s;
  out = m;
  return CodecStatus::kOk;
}

// ---------------------------------------------------------------- arm state A
CodecStatus encode(const ArmStateKinematicsMsg& m, std::uint8_t node, CanFrame& out) noexcept {
  if (node > kMaxNodeId || static_cast<std::uint8_t>(m.mode) > 3) return CodecStatus::kInvalidInput;
  CanFrame f =
      beginFrame(armStateKinematicsId(node), m.sequence, static_cast<std::uint8_t>(m.mode));
  Writer w(f.data);
  w.fixed32(m.q, scale::kJointPosition, range::kJointPosition);
  w.fixed32(m.dq, scale::kJointVelocity, range::kJointVelocity);
  return finish(w, f, out);
}

CodecStatus decode(const CanFrame& f, std::uint8_t node, ArmStateKinematicsMsg& out) noexcept {
  if (auto s = checkEnvelope(f, armStateKinematicsId(node), node, 3); s != CodecStatus::kOk)
    return s;
  ArmStateKinematicsMsg m;
  m.sequence = sequenceOf(f);
  m.mode = static_cast<ArmDeviceMode>(f.data[3]);
  Reader r(f.data);
  r.fixed32(m.q, scale::kJointPosition, range::kJointPosition);
  r.fixed32(m.dq, scale::kJointVelocity, range::kJointVelocity);
  if (auto s = rangeVerdict(r); s != CodecStatus::kOk) return s;
  out = m;
  return CodecStatus::kOk;
}

// ---------------------------------------------------------------- arm state B
CodecStatus encode(const ArmStateDynamicsMsg& m, std::uint8_t node, CanFrame& out) noexcept {
  if (node > kMaxNodeId || static_cast<std::uint8_t>(m.mode) > 3 ||
      (m.status & ~kArmStatusDefinedMask) != 0)
    return CodecStatus::kInvalidInput;
  CanFrame f = beginFrame(armStateDynamicsId(node), m.sequence, static_cast<std::uint8_t>(m.mode));
  Writer w(f.data);
  w.fixed32(m.tau_J, scale::kJointTorque, range::kJointTorque);
  for (int i = 0; i < 3; ++i) w.fixed32(m.wrench_F[i], scale::kWrenchTorque, range::kWrenchTorque);
  for (int i = 3; i < 6; ++i) w.fixed32(m.wrench_F[i], scale::kWrenchForce, range::kWrenchForce);
  w.u16(m.command_sequence_echo);
  w.u16(m.status);
  return finish(w, f, out);
}

CodecStatus decode(const CanFrame& f, std::uint8_t node, ArmStateDynamicsMsg& out) noexcept {
  if (auto s = checkEnvelope(f, armStateDynamicsId(node), node, 3); s != CodecStatus::kOk) return s;
  ArmStateDynamicsMsg m;
  m.sequence = sequenceOf(f);
  m.mode = static_cast<ArmDeviceMode>(f.data[3]);
  Reader r(f.data);
  r.fixed32(m.tau_J, scale::kJointTorque, range::kJointTorque);
  for (int i = 0; i < 3; ++i) m.wrench_F[i] = r.fixed32(scale::kWrenchTorque, range::kWrenchTorque);
  for (int i = 3; i < 6; ++i) m.wrench_F[i] = r.fixed32(scale::kWrenchForce, range::kWrenchForce);
  m.command_sequence_echo = r.u16();
  m.status = r.u16();
  if ((m.status & ~kArmStatusDefinedMask) != 0) return CodecStatus::kReservedNotZero;
  if (auto s = rangeVerdict(r); s != CodecStatus::kOk) return s;
  out = m;
  return CodecStatus::kOk;
}

// ---------------------------------------------------------------- haptic command
CodecStatus encode(const HapticCommandMsg& m, std::uint8_t node, CanFrame& out) noexcept {
  if (node > kMaxNodeId || static_cast<std::uint8_t>(m.mode) > 2) return CodecStatus::kInvalidInput;
  CanFrame f = beginFrame(hapticCommandId(node), m.sequence, static_cast<std::uint8_t>(m.mode));
  Writer w(f.data);
  w.fixed32(m.force, scale::kHapticForce, range::kHapticForce);
  w.fixed32(m.torque, scale::kHapticTorque, range::kHapticTorque);
  w.fixed32(m.gripper_force, scale::kGripperForce, range::kGripperForce);
  return finish(w, f, out);
}

CodecStatus decode(const CanFrame& f, std::uint8_t node, HapticCommandMsg& out) noexcept {
  if (auto s = checkEnvelope(f, hapticCommandId(node), node, 2); s != CodecStatus::kOk) return s;
  HapticCommandMsg m;
  m.sequence = sequenceOf(f);
  m.mode = static_cast<HapticCommandMode>(f.data[3]);
  Reader r(f.data);
  r.fixed32(m.force, scale::kHapticForce, range::kHapticForce);
  r.fixed32(m.torque, scale::kHapticTorque, range::kHapticTorque);
  m.gripper_force = r.fixed32(scale::kGripperForce, range::kGripperForce);
  if (auto s = rangeVerdict(r); s != CodecStatus::kOk) return s;
  out = m;
  return CodecStatus::kOk;
}

// ---------------------------------------------------------------- haptic state
namespace {
bool unitQuaternion(const std::array<double, 4>& q) noexcept {
  double n2 = 0.0;
  for (double x : q) {
    if (!std::isfinite(x)) return false;
    n2 += x * x;
  }
  return std::fabs(std::sqrt(n2) - 1.0) <= range::kQuaternionNormTol;
}
}  // namespace

CodecStatus encode(const HapticStateMsg& m, std::uint8_t node, CanFrame& out) noexcept {
  if (node > kMaxNodeId || static_cast<std::uint8_t>(m.mode) > 3 || !unitQuaternion(m.quaternion) ||
      (m.status & ~kHapticStatusDefinedMask) != 0 || (m.buttons & ~kHapticButtonsDefinedMask) != 0)
    return CodecStatus::kInvalidInput;
  CanFrame f = beginFrame(hapticStateId(node), m.sequence, static_cast<std::uint8_t>(m.mode));
  Writer w(f.data);
  w.fixed32(m.position, scale::kHapticPosition, range::kHapticPosition);
  w.fixed32(m.quaternion, scale::kQuaternion, 1.0 + range::kQuaternionNormTol);
  w.fixed16(m.linear_velocity, scale::kHapticLinVel, range::kHapticLinVel);
  w.fixed16(m.angular_velocity, scale::kHapticAngVel, range::kHapticAngVel);
  w.fixed32(m.gripper_angle, scale::kGripperAngle, range::kGripperAngle);
  w.fixed16(m.gripper_velocity, scale::kGripperVel, range::kGripperVel);
  w.u16(m.buttons);
  w.u16(m.status);
  w.u16(m.command_sequence_echo);
  return finish(w, f, out);
}

CodecStatus decode(const CanFrame& f, std::uint8_t node, HapticStateMsg& out) noexcept {
  if (auto s = checkEnvelope(f, hapticStateId(node), node, 3); s != CodecStatus::kOk) return s;
  HapticStateMsg m;
  m.sequence = sequenceOf(f);
  m.mode = static_cast<HapticDeviceMode>(f.data[3]);
  Reader r(f.data);
  r.fixed32(m.position, scale::kHapticPosition, range::kHapticPosition);
  r.fixed32(m.quaternion, scale::kQuaternion, 1.0 + range::kQuaternionNormTol);
  r.fixed16(m.linear_velocity, scale::kHapticLinVel, range::kHapticLinVel);
  r.fixed16(m.angular_velocity, scale::kHapticAngVel, range::kHapticAngVel);
  m.gripper_angle = r.fixed32(scale::kGripperAngle, range::kGripperAngle);
  m.gripper_velocity = r.fixed16(scale::kGripperVel, range::kGripperVel);
  m.buttons = r.u16();
  m.status = r.u16();
  m.command_sequence_echo = r.u16();
  if ((m.status & ~kHapticStatusDefinedMask) != 0 || (m.buttons & ~kHapticButtonsDefinedMask) != 0)
    return CodecStatus::kReservedNotZero;
  if (auto s = rangeVerdict(r); s != CodecStatus::kOk) return s;
  if (!unitQuaternion(m.quaternion)) return CodecStatus::kOutOfRange;
  out = m;
  return CodecStatus::kOk;
}

}  // namespace bimanual::hal::can
