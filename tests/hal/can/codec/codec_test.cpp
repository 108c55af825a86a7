// CAN FD protocol codecs: round trips, resolution, and rejection of every corruption class.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "bimanual/hal/can/codec/crc32c.hpp"
#include "bimanual/hal/can/codec/protocol.hpp"

namespace bimanual::hal::can {
namespace {

constexpr std::uint8_t kNode = 3;

ArmStateKinematicsMsg sampleKinematics() {
  ArmStateKinematicsMsg m;
  m.sequence = 65535;
  m.mode = ArmDeviceMode::kTorque;
  m.q = {2.8973, -1.7628, 0.123456, -3.0718, 0.0, 3.7525, -2.8973};
  m.dq = {2.175, -2.175, 0.000001, 0.5, -2.61, 2.61, 0.0};
  return m;
}

ArmStateDynamicsMsg sampleDynamics() {
  ArmStateDynamicsMsg m;
  m.sequence = 42;
  m.mode = ArmDeviceMode::kHold;
  m.tau_J = {87.0, -87.0, 12.3456, 0.0001, -12.0, 12.0, 0.5};
  m.wrench_F = {1.5, -0.25, 0.01, 10.0, -20.0, -150.0};
  m.command_sequence_echo = 41;
  m.status = kArmStatusTorqueClamped | kArmStatusJointLimit;
  return m;
}

HapticStateMsg sampleHaptic() {
  HapticStateMsg m;
  m.sequence = 7;
  m.mode = HapticDeviceMode::kForce;
  m.position = {0.075, -0.05, 0.0123456};
  const double a = 0.3;
  m.quaternion = {std::cos(a), std::sin(a) * 0.6, 0.0, std::sin(a) * 0.8};
  m.linear_velocity = {1.2345, -0.5, 0.0};
  m.angular_velocity = {3.0, -2.5, 0.001};
  m.gripper_angle = 0.5235987;
  m.gripper_velocity = -1.5;
  m.buttons = 0x03;
  m.status = kHapticStatusForceClamped;
  m.command_sequence_echo = 6;
  return m;
}

TEST(CanCrc, KnownVector) {
  // CRC-32C check value of "123456789" (RFC 3720 / the CRC catalogue).
  const std::uint8_t s[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(crc32c(s, sizeof s), 0xE3069283u);
}

TEST(CanCodec, ArmCommandRoundTripWithinResolution) {
  ArmCommandMsg m;
  m.sequence = 1234;
  m.mode = ArmCommandMode::kTorque;
  m.tau = {87.0, -87.0, 1.23456, -0.00004, 12.0, -12.0, 199.9999};
  CanFrame f;
  ASSERT_EQ(encode(m, kNode, f), CodecStatus::kOk);
  EXPECT_EQ(f.id, 0x103u);
  EXPECT_EQ(f.len, 64);
  EXPECT_TRUE(f.flags & kFlagFd);
  EXPECT_TRUE(f.flags & kFlagBrs);
  ArmCommandMsg d;
  ASSERT_EQ(decode(f, kNode, d), CodecStatus::kOk);
  EXPECT_EQ(d.sequence, 1234);
  EXPECT_EQ(d.mode, ArmCommandMode::kTorque);
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(d.tau[i], m.tau[i], 0.5 * scale::kJointTorque);
}

TEST(CanCodec, ArmStateRoundTripWithinResolution) {
  const auto k = sampleKinematics();
  const auto y = sampleDynamics();
  CanFrame fk, fy;
  ASSERT_EQ(encode(k, kNode, fk), CodecStatus::kOk);
  ASSERT_EQ(encode(y, kNode, fy), CodecStatus::kOk);
  EXPECT_EQ(fk.id, 0x113u);
  EXPECT_EQ(fy.id, 0x123u);
  ArmStateKinematicsMsg dk;
  ArmStateDynamicsMsg dy;
  ASSERT_EQ(decode(fk, kNode, dk), CodecStatus::kOk);
  ASSERT_EQ(decode(fy, kNode, dy), CodecStatus::kOk);
  EXPECT_EQ(dk.sequence, 65535);
  EXPECT_EQ(dk.mode, ArmDeviceMode::kTorque);
  for (int i = 0; i < 7; ++i) {
    EXPECT_NEAR(dk.q[i], k.q[i], 0.5e-6);
    EXPECT_NEAR(dk.dq[i], k.dq[i], 0.5e-6);
    EXPECT_NEAR(dy.tau_J[i], y.tau_J[i], 0.5e-4);
  }
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(dy.wrench_F[i], y.wrench_F[i], 0.5e-4);
  EXPECT_EQ(dy.command_sequence_echo, 41);
  EXPECT_EQ(dy.status, y.status);
  EXPECT_EQ(dy.mode, ArmDeviceMode::kHold);
}

TEST(CanCodec, HapticRoundTripWithinResolution) {
  const auto h = sampleHaptic();
  CanFrame f;
  ASSERT_EQ(encode(h, kNode, f), CodecStatus::kOk);
  EXPECT_EQ(f.id, 0x213u);
  HapticStateMsg d;
  ASSERT_EQ(decode(f, kNode, d), CodecStatus::kOk);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(d.position[i], h.position[i], 0.5e-6);
    EXPECT_NEAR(d.linear_velocity[i], h.linear_velocity[i], 0.5e-4);
    EXPECT_NEAR(d.angular_velocity[i], h.angular_velocity[i], 0.5e-3);
  }
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(d.quaternion[i], h.quaternion[i], 1e-9);
  EXPECT_NEAR(d.gripper_angle, h.gripper_angle, 0.5e-6);
  EXPECT_NEAR(d.gripper_velocity, h.gripper_velocity, 0.5e-3);
  EXPECT_EQ(d.buttons, 0x03);
  EXPECT_EQ(d.status, kHapticStatusForceClamped);
  EXPECT_EQ(d.command_sequence_echo, 6);

  HapticCommandMsg c;
  c.sequence = 9;
  c.mode = HapticCommandMode::kForce;
  c.force = {12.0, -3.5, 0.00001};
  c.torque = {0.2, -0.1, 0.000001};
  c.gripper_force = -8.0;
  ASSERT_EQ(encode(c, kNode, f), CodecStatus::kOk);
  HapticCommandMsg dc;
  ASSERT_EQ(decode(f, kNode, dc), CodecStatus::kOk);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(dc.force[i], c.force[i], 0.5e-5);
    EXPECT_NEAR(dc.torque[i], c.torque[i], 0.5e-6);
  }
  EXPECT_NEAR(dc.gripper_force, -8.0, 0.5e-5);
  EXPECT_EQ(dc.mode, HapticCommandMode::kForce);
}

TEST(CanCodec, EncodersRejectNonFiniteAndOutOfRange) {
  CanFrame f;
  f.id = 0xABC;
  ArmCommandMsg c;
  c.tau[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(encode(c, kNode, f), CodecStatus::kInvalidInput);
  EXPECT_EQ(f.id, 0xABCu) << "output untouched on failure";
  c.tau[2] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(encode(c, kNode, f), CodecStatus::kInvalidInput);
  c.tau[2] = 200.01;
  EXPECT_EQ(encode(c, kNode, f), CodecStatus::kInvalidInput);
  c.tau[2] = 0.0;
  EXPECT_EQ(encode(c, 16, f), CodecStatus::kInvalidInput) << "node id > 15";
  auto k = sampleKinematics();
  k.dq[0] = 10.5;
  EXPECT_EQ(encode(k, kNode, f), CodecStatus::kInvalidInput);
  auto h = sampleHaptic();
  h.quaternion = {1.0, 0.1, 0.0, 0.0};  // not unit
  EXPECT_EQ(encode(h, kNode, f), CodecStatus::kInvalidInput);
  h = sampleHaptic();
  h.buttons = 0x100;
  EXPECT_EQ(encode(h, kNode, f), CodecStatus::kInvalidInput);
}

// A valid kinematics frame, and a helper asserting that a damaged copy is rejected with `want`
// and the output left untouched.
class CanCorruption : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(encode(sampleKinematics(), kNode, good_), CodecStatus::kOk); }
  void expectRejected(const CanFrame& bad, CodecStatus want) {
    ArmStateKinematicsMsg out;
    out.sequence = 999;
    EXPECT_EQ(decode(bad, kNode, out), want);
    EXPECT_EQ(out.sequence, 999) << "a rejected frame must not touch the output";
  }
  CanFrame good_;
};

TEST_F(CanCorruption, EverySingleBitFlipIsRejected) {
  int rejected = 0;
  for (int bit = 0; bit < 64 * 8; ++bit) {
    CanFrame bad = good_;
    bad.data[bit / 8] = static_cast<std::uint8_t>(bad.data[bit / 8] ^ (1u << (bit % 8)));
    ArmStateKinematicsMsg out;
    const CodecStatus s = decode(bad, kNode, out);
    EXPECT_EQ(s, CodecStatus::kBadChecksum) << "bit " << bit;
    rejected += s != CodecStatus::kOk;
  }
  EXPECT_EQ(rejected, 512);
}

TEST_F(CanCorruption, BurstErrorsAreRejected) {
  // CRC-32C detects every burst up to 32 bits; try all 8..32-bit bursts of ones.
  for (int len = 8; len <= 32; len += 8) {
    for (int start = 0; start + len <= 512; start += 7) {
      CanFrame bad = good_;
      for (int b = start; b < start + len; ++b)
        bad.data[b / 8] = static_cast<std::uint8_t>(bad.data[b / 8] ^ (1u << (b % 8)));
      ArmStateKinematicsMsg out;
      EXPECT_NE(decode(bad, kNode, out), CodecStatus::kOk) << len << "@" << start;
    }
  }
}

TEST_F(CanCorruption, WrongLength) {
  for (std::uint8_t len : {0, 8, 12, 32, 48, 63}) {
    CanFrame bad = good_;
    bad.len = len;
    expectRejected(bad, CodecStatus::kBadLength);
  }
}

TEST_F(CanCorruption, ClassicErrorRtrOrExtendedFrame) {
  for (std::uint8_t flags :
       {std::uint8_t{0}, std::uint8_t{kFlagFd | kFlagError}, std::uint8_t{kFlagFd | kFlagRtr},
        std::uint8_t{kFlagFd | kFlagExtended}}) {
    CanFrame bad = good_;
    bad.flags = flags;
    expectRejected(bad, CodecStatus::kNotFd);
  }
}

TEST_F(CanCorruption, WrongIdentifierOrNode) {
  CanFrame bad = good_;
  bad.id = armStateKinematicsId(kNode + 1);
  expectRejected(bad, CodecStatus::kBadId);
  bad.id = armStateDynamicsId(kNode);
  expectRejected(bad, CodecStatus::kBadId);
  // Even a resealed frame with the wrong id: the id is part of the CRC and of the check.
  bad = good_;
  ArmStateDynamicsMsg other;
  EXPECT_EQ(decode(bad, kNode, other), CodecStatus::kBadId);
  // A frame moved to another id without resealing fails the CRC that covers the id.
  bad = good_;
  bad.id = armStateKinematicsId(kNode + 1);
  EXPECT_FALSE(checksumOk(bad));
}

TEST_F(CanCorruption, ResealedSemanticCorruption) {
  CanFrame bad = good_;
  bad.data[2] = 2;  // version
  sealFrame(bad);
  expectRejected(bad, CodecStatus::kBadVersion);
  bad = good_;
  bad.data[3] = 4;  // mode
  sealFrame(bad);
  expectRejected(bad, CodecStatus::kBadMode);
  bad = good_;
  // q[0] = +7 rad (beyond 2*pi), raw 7'000'000 little endian
  const std::int32_t raw = 7000000;
  for (int i = 0; i < 4; ++i) bad.data[4 + i] = static_cast<std::uint8_t>(raw >> (8 * i));
  sealFrame(bad);
  expectRejected(bad, CodecStatus::kOutOfRange);
}

TEST(CanCodec, ReservedBytesMustBeZero) {
  ArmCommandMsg c;
  CanFrame f;
  ASSERT_EQ(encode(c, kNode, f), CodecStatus::kOk);
  f.data[40] = 1;  // beyond the 7 torques
  sealFrame(f);
  ArmCommandMsg out;
  EXPECT_EQ(decode(f, kNode, out), CodecStatus::kReservedNotZero);
  ArmStateDynamicsMsg y = sampleDynamics();
  ASSERT_EQ(encode(y, kNode, f), CodecStatus::kOk);
  f.data[59] = 0x80;  // status word high byte: undefined bits
  sealFrame(f);
  ArmStateDynamicsMsg yo;
  EXPECT_EQ(decode(f, kNode, yo), CodecStatus::kReservedNotZero);
}

TEST(CanCodec, HapticQuaternionMustBeUnit) {
  CanFrame f;
  ASSERT_EQ(encode(sampleHaptic(), kNode, f), CodecStatus::kOk);
  // Scale w by ~1.5: still inside the per-component range, but the norm is off.
  std::int32_t w = 0;
  for (int i = 0; i < 4; ++i) w |= static_cast<std::int32_t>(f.data[16 + i]) << (8 * i);
  w = w / 2 * 3 > 1073741824 ? 1073741824 : w / 2 * 3;
  for (int i = 0; i < 4; ++i) f.data[16 + i] = static_cast<std::uint8_t>(w >> (8 * i));
  sealFrame(f);
  HapticStateMsg out;
  EXPECT_EQ(decode(f, kNode, out), CodecStatus::kOutOfRange);
}

TEST(CanSequence, NextGapDuplicateOldWithWrap) {
  EXPECT_EQ(checkSequence(10, 11).verdict, SequenceVerdict::kNext);
  EXPECT_EQ(checkSequence(65535, 0).verdict, SequenceVerdict::kNext);
  const auto g = checkSequence(65534, 2);
  EXPECT_EQ(g.verdict, SequenceVerdict::kGap);
  EXPECT_EQ(g.missing, 3);
  EXPECT_EQ(checkSequence(7, 7).verdict, SequenceVerdict::kDuplicate);
  EXPECT_EQ(checkSequence(7, 6).verdict, SequenceVerdict::kOld);
  EXPECT_EQ(checkSequence(2, 65535).verdict, SequenceVerdict::kOld);
  EXPECT_FALSE(checkSequence(7, 6).accept());
  EXPECT_TRUE(checkSequence(7, 9).accept());
}

TEST(CanCodec, ClassifyIds) {
  std::uint8_t node = 0;
  EXPECT_EQ(classifyId(0x105, &node), MessageKind::kArmCommand);
  EXPECT_EQ(node, 5);
  EXPECT_EQ(classifyId(0x11F, &node), MessageKind::kArmStateKinematics);
  EXPECT_EQ(classifyId(0x121), MessageKind::kArmStateDynamics);
  EXPECT_EQ(classifyId(0x200), MessageKind::kHapticCommand);
  EXPECT_EQ(classifyId(0x21A), MessageKind::kHapticState);
  EXPECT_EQ(classifyId(0x7FF), MessageKind::kUnknown);
}

}  // namespace
}  // namespace bimanual::hal::can
