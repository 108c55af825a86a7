// CanArm / CanHaptic over the in-process loopback bus against the reactive device models, with
// the gremlin injecting each fault class. One test cycle = host read, host write, device poll.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "bimanual/firmware/alloc_probe/alloc_probe.hpp"
#include "bimanual/hal/can/host/can_arm.hpp"
#include "bimanual/hal/can/host/can_haptic.hpp"
#include "bimanual/hal/can/device/device.hpp"
#include "bimanual/hal/can/device/gremlin.hpp"
#include "bimanual/hal/can/transport/loopback_transport.hpp"

namespace bimanual::hal::can {
namespace {

constexpr std::uint8_t kNode = 1;

CanArmConfig noWait() {
  CanArmConfig c;
  c.start_timeout_ms = 0;
  return c;
}
CanHapticConfig hapticNoWait() {
  CanHapticConfig c;
  c.start_timeout_ms = 0;
  return c;
}

struct ArmRig {
  explicit ArmRig(const GremlinConfig& g = {}, int max_missing = 3)
      : host_tp(bus),
        dev_tp(bus),
        gremlin(dev_tp, withCycleId(g)),
        device(gremlin, plant, kNode),
        arm(host_tp, config(max_missing)) {
    EXPECT_TRUE(arm.open().ok());
    EXPECT_TRUE(arm.configure().ok());
    EXPECT_TRUE(arm.start().ok());
    device.poll();  // answers the idle command sent by start()
  }
  static GremlinConfig withCycleId(GremlinConfig g) {
    g.cycle_id = armStateKinematicsId(kNode);
    return g;
  }
  static CanArmConfig config(int max_missing) {
    CanArmConfig c;
    c.node = kNode;
    c.max_missing_cycles = max_missing;
    c.name = "test_arm";
    c.start_timeout_ms = 0;  // single-threaded loopback: the device answers after start()
    return c;
  }
  // One control cycle; returns the read status.
  Status cycle(const ArmCommand& cmd = ArmCommand{}) {
    const Status s = arm.read(state);
    (void)arm.write(cmd);
    device.poll();
    return s;
  }
  LoopbackBus bus;
  LoopbackTransport host_tp, dev_tp;
  Gremlin gremlin;
  DoubleIntegratorArm plant;
  ArmDevice device;
  CanArm arm;
  ArmState state;
};

TEST(CanArm, DeclaresNoGravityCompensationAndLifecycle) {
  LoopbackBus bus;
  LoopbackTransport tp(bus);
  CanArm arm(tp, noWait());
  EXPECT_FALSE(arm.compensatesGravity());
  ArmState s;
  EXPECT_EQ(arm.read(s).code(), StatusCode::kInvalidState);
  EXPECT_EQ(arm.write(ArmCommand{}).code(), StatusCode::kInvalidState);
  CanArmConfig bad;
  bad.max_missing_cycles = 0;
  CanArm arm2(tp, bad);
  ASSERT_TRUE(arm2.open().ok());
  EXPECT_EQ(arm2.configure().code(), StatusCode::kInvalidArgument);
  // With a start timeout and nobody answering, start() fails and the arm is not running.
  CanArmConfig waiting;
  waiting.start_timeout_ms = 5;
  CanArm arm3(tp, waiting);
  ASSERT_TRUE(arm3.open().ok() && arm3.configure().ok());
  EXPECT_EQ(arm3.start().code(), StatusCode::kNotReady);
  EXPECT_EQ(arm3.lifecycle(), Lifecycle::kConfigured);
}

TEST(CanArm, RoundTripStateMatchesPlantAndCommandReachesIt) {
  ArmRig rig;
  ArmCommand cmd;
  cmd.tau_d << 1.0, -2.0, 0.5, 0.0, 0.1, -0.1, 0.05;
  for (int k = 0; k < 200; ++k) ASSERT_TRUE(rig.cycle(cmd).ok()) << k;
  ASSERT_TRUE(rig.arm.read(rig.state).ok());
  for (int i = 0; i < 7; ++i) {
    EXPECT_NEAR(rig.state.q[i], rig.plant.q[i], 1e-6);
    EXPECT_NEAR(rig.state.dq[i], rig.plant.dq[i], 1e-6);
    EXPECT_NEAR(rig.state.tau_J[i], cmd.tau_d[i], 1e-4) << "drive applied the command";
  }
  EXPECT_EQ(rig.state.mode, RobotMode::kMove);
  EXPECT_EQ(rig.state.sequence, 201u);
  EXPECT_DOUBLE_EQ(rig.state.control_command_success_rate, 1.0);
  EXPECT_EQ(rig.arm.counters().lost_frames, 0u);
  EXPECT_EQ(rig.arm.counters().rejectedCorrupt(), 0u);
  EXPECT_EQ(rig.device.counters().commands_lost, 0u);
  EXPECT_GT(rig.state.dq[0], 0.0) << "positive torque accelerates joint 1 forward";
}

TEST(CanArm, ReadAndWriteDoNotAllocate) {
  ArmRig rig;
  ArmCommand cmd;
  cmd.tau_d.setConstant(0.5);
  ASSERT_TRUE(rig.cycle(cmd).ok());
  bimanual::rt::AllocationScope scope;
  for (int k = 0; k < 1000; ++k) (void)rig.cycle(cmd);
  EXPECT_EQ(scope.count(), 0u);
}

TEST(CanArm, SaturatesToTauMaxAndRejectsNaN) {
  ArmRig rig;
  ArmCommand cmd;
  cmd.tau_d << 500.0, -500.0, 0.0, 0.0, 13.0, 0.0, -100.0;
  ASSERT_TRUE(rig.cycle(cmd).ok());
  ASSERT_TRUE(rig.cycle(cmd).ok());
  EXPECT_NEAR(rig.plant.tau[0], 87.0, 1e-9);
  EXPECT_NEAR(rig.plant.tau[1], -87.0, 1e-9);
  EXPECT_NEAR(rig.plant.tau[4], 12.0, 1e-9);
  EXPECT_NEAR(rig.plant.tau[6], -12.0, 1e-9);
  EXPECT_EQ(rig.state.tau_saturated_mask, 0b1010011);
  ArmCommand nan = cmd;
  nan.tau_d[3] = std::numeric_limits<double>::quiet_NaN();
  ASSERT_TRUE(rig.arm.read(rig.state).ok());
  EXPECT_EQ(rig.arm.write(nan).code(), StatusCode::kInvalidArgument);
  rig.device.poll();
  EXPECT_EQ(rig.plant.mode, ArmDeviceMode::kHold) << "a NaN command puts the drive in hold";
  EXPECT_EQ(rig.arm.counters().invalid_commands, 1u);
}

TEST(CanArm, MissingFramesLatchFaultWithinConfiguredCyclesUntilReset) {
  for (int max_missing : {1, 3, 5}) {
    GremlinConfig g;
    g.drop_burst = {20, 50};
    ArmRig rig(g, max_missing);
    int first_bad = -1, fault_at = -1;
    for (int k = 0; k < 100; ++k) {
      const Status s = rig.cycle();
      if (first_bad < 0 && !s.ok()) first_bad = k;
      if (s.code() == StatusCode::kFault) {
        fault_at = k;
        break;
      }
      if (!s.ok()) {
        EXPECT_EQ(s.code(), StatusCode::kStale);
      }
    }
    ASSERT_GE(first_bad, 0);
    EXPECT_EQ(fault_at - first_bad + 1, max_missing) << "fault on the max_missing-th missed read";
    EXPECT_EQ(rig.state.mode, RobotMode::kDisconnected);
    // Latched: the burst ends at cycle 70, yet the fault stays.
    for (int k = 0; k < 100; ++k) EXPECT_EQ(rig.cycle().code(), StatusCode::kFault);
    EXPECT_EQ(rig.plant.mode, ArmDeviceMode::kHold) << "the drive is held while latched";
    EXPECT_STRNE(rig.arm.faultReason(), "");
    ASSERT_TRUE(rig.arm.reset().ok());
    EXPECT_EQ(rig.cycle().code(), StatusCode::kNotReady);  // first read after reset: no sample yet
    for (int k = 0; k < 10; ++k) EXPECT_TRUE(rig.cycle().ok()) << k;
    EXPECT_EQ(rig.arm.counters().faults_latched, 1u);
  }
}

TEST(CanArm, ShortDropBelowThresholdIsStaleNotFault) {
  GremlinConfig g;
  g.drop_burst = {10, 2};
  ArmRig rig(g, 3);
  int stale = 0;
  for (int k = 0; k < 50; ++k) {
    const Status s = rig.cycle();
    ASSERT_NE(s.code(), StatusCode::kFault) << k;
    stale += s.code() == StatusCode::kStale;
  }
  EXPECT_EQ(stale, 2);
  EXPECT_EQ(rig.arm.counters().lost_frames, 2u);
  EXPECT_LT(rig.state.control_command_success_rate, 1.0);
}

TEST(CanArm, CorruptFramesAreRejectedAndCounted) {
  GremlinConfig g;
  g.corrupt = {10, 30};
  g.corrupt_every = 1;  // every frame of 30 cycles: bit flips, truncations, CRC damage
  ArmRig rig(g, 1000);  // keep running to count
  ArmState last;
  for (int k = 0; k < 60; ++k) {
    const Status s = rig.cycle();
    if (s.ok()) last = rig.state;
    if (k >= 12 && k < 40) {
      EXPECT_EQ(s.code(), StatusCode::kStale) << "corrupted cycles never yield a sample, k=" << k;
    }
  }
  EXPECT_EQ(rig.gremlin.gremlinCounters().corrupted, 60u);
  EXPECT_EQ(rig.arm.counters().rejectedCorrupt(), 60u);
  EXPECT_GT(rig.arm.counters().rejected_checksum, 0u);
  EXPECT_GT(rig.arm.counters().rejected_length, 0u);
}

TEST(CanArm, CorruptionLatchesFaultWithDefaultThreshold) {
  GremlinConfig g;
  g.corrupt = {10, FaultWindow::kForever};
  ArmRig rig(g);
  int fault_at = -1;
  for (int k = 0; k < 30 && fault_at < 0; ++k)
    if (rig.cycle().code() == StatusCode::kFault) fault_at = k;
  // Test cycle k reads device cycle k (cycle 0 answered start()'s idle command): reads 10, 11
  // and 12 find no valid sample; the third latches.
  EXPECT_EQ(fault_at, 12);
}

TEST(CanArm, DuplicatesAndReorderedFramesAreNeverUsed) {
  GremlinConfig g;
  g.duplicate = {5, 20};
  g.reorder = {40, 20};
  ArmRig rig(g, 1000);
  std::uint64_t last_seq = 0;
  for (int k = 0; k < 80; ++k) {
    const Status s = rig.cycle();
    if (s.ok()) {
      EXPECT_GT(rig.state.sequence, last_seq);
      last_seq = rig.state.sequence;
    }
  }
  EXPECT_GE(rig.arm.counters().duplicates, 40u);  // 20 cycles x 2 frames
  EXPECT_GT(rig.arm.counters().out_of_order, 0u);
  EXPECT_GT(rig.arm.counters().lost_frames, 0u) << "the overtaken samples are lost, not used";
}

TEST(CanArm, OldFrameAfterNewerIsRejectedExplicitly) {
  LoopbackBus bus;
  LoopbackTransport host(bus), dev(bus);
  CanArm arm(host, noWait());
  ASSERT_TRUE(arm.open().ok() && arm.configure().ok() && arm.start().ok());
  auto sendPair = [&](std::uint16_t seq, double q0) {
    ArmStateKinematicsMsg k;
    k.sequence = seq;
    k.q[0] = q0;
    ArmStateDynamicsMsg d;
    d.sequence = seq;
    CanFrame a, b;
    ASSERT_EQ(encode(k, 1, a), CodecStatus::kOk);
    ASSERT_EQ(encode(d, 1, b), CodecStatus::kOk);
    ASSERT_TRUE(dev.send(a).ok());
    ASSERT_TRUE(dev.send(b).ok());
  };
  ArmState s;
  sendPair(100, 0.1);
  ASSERT_TRUE(arm.read(s).ok());
  EXPECT_NEAR(s.q[0], 0.1, 1e-9);
  sendPair(99, 0.9);   // older
  sendPair(100, 0.9);  // duplicate
  EXPECT_EQ(arm.read(s).code(), StatusCode::kStale);
  EXPECT_NEAR(s.q[0], 0.1, 1e-9) << "old/duplicate frames never used";
  EXPECT_EQ(arm.counters().out_of_order, 2u);
  EXPECT_EQ(arm.counters().duplicates, 2u);
  // Kinematics of 101 with dynamics of 102 never make a sample.
  ArmStateKinematicsMsg k;
  k.sequence = 101;
  ArmStateDynamicsMsg d;
  d.sequence = 102;
  CanFrame a, b;
  ASSERT_EQ(encode(k, 1, a), CodecStatus::kOk);
  ASSERT_EQ(encode(d, 1, b), CodecStatus::kOk);
  ASSERT_TRUE(dev.send(a).ok() && dev.send(b).ok());
  EXPECT_EQ(arm.read(s).code(), StatusCode::kStale);
  sendPair(103, 0.3);
  ASSERT_TRUE(arm.read(s).ok());
  EXPECT_NEAR(s.q[0], 0.3, 1e-9);
  EXPECT_EQ(arm.counters().lost_frames, 2u);  // 101, 102
}

TEST(CanArm, BabbleIsBoundedPerReadAndDoesNotStallTheLoop) {
  GremlinConfig g;
  g.babble = {10, 100};
  g.babble_frames_per_cycle = 40;
  g.babble_id = armStateKinematicsId(kNode);  // worst case: junk on our own identifier
  ArmRig rig(g);
  int faults = 0;
  for (int k = 0; k < 150; ++k) faults += rig.cycle().code() == StatusCode::kFault;
  EXPECT_EQ(faults, 0) << "40 junk frames per cycle fit the drain budget: no sample lost";
  EXPECT_EQ(rig.arm.counters().lost_frames, 0u);
  EXPECT_GE(rig.arm.counters().rejected_checksum, 3900u);

  GremlinConfig flood = g;
  flood.babble_frames_per_cycle = 400;  // far beyond the 64-frame budget
  ArmRig rig2(flood, 1000);
  std::uint64_t before = rig2.arm.counters().rx_budget_exhausted;
  for (int k = 0; k < 30; ++k) (void)rig2.cycle();
  EXPECT_GT(rig2.arm.counters().rx_budget_exhausted, before) << "read() stops at its budget";
}

TEST(CanArm, BusOffLatchesFault) {
  GremlinConfig g;
  g.bus_off_at = 15;
  ArmRig rig(g);
  int fault_at = -1;
  for (int k = 0; k < 40 && fault_at < 0; ++k)
    if (rig.cycle().code() == StatusCode::kFault) fault_at = k;
  EXPECT_EQ(fault_at, 15) << "the error frame arrives with cycle 15";
  EXPECT_STREQ(rig.arm.faultReason(), "can_arm: bus-off");
  EXPECT_EQ(rig.arm.counters().bus_off, 1u);
}

TEST(CanArm, SilentDeviceLatchesFaultAndDeviceFaultBitToo) {
  GremlinConfig g;
  g.silent_from = 5;
  ArmRig rig(g);
  int fault_at = -1;
  for (int k = 0; k < 40 && fault_at < 0; ++k)
    if (rig.cycle().code() == StatusCode::kFault) fault_at = k;
  EXPECT_EQ(fault_at, 7);

  LoopbackBus bus;
  LoopbackTransport host(bus), dev(bus);
  CanArm arm(host, noWait());
  ASSERT_TRUE(arm.open().ok() && arm.configure().ok() && arm.start().ok());
  ArmStateKinematicsMsg k;
  ArmStateDynamicsMsg d;
  d.status = kArmStatusFault;
  CanFrame a, b;
  ASSERT_EQ(encode(k, 1, a), CodecStatus::kOk);
  ASSERT_EQ(encode(d, 1, b), CodecStatus::kOk);
  ASSERT_TRUE(dev.send(a).ok() && dev.send(b).ok());
  ArmState s;
  EXPECT_EQ(arm.read(s).code(), StatusCode::kFault);
}

TEST(CanArm, DelayedFramesAreStaleThenLateButNeverOutOfOrder) {
  GremlinConfig g;
  g.delay = {10, 2};
  g.delay_cycles = 2;
  ArmRig rig(g);
  for (int k = 0; k < 40; ++k) EXPECT_NE(rig.cycle().code(), StatusCode::kFault) << k;
  EXPECT_GT(rig.gremlin.gremlinCounters().delayed, 0u);
}

// ---------------------------------------------------------------------------------- haptic
struct HapticRig {
  explicit HapticRig(const GremlinConfig& g = {})
      : host_tp(bus),
        dev_tp(bus),
        gremlin(dev_tp, g),
        device(gremlin, plant, kNode),
        haptic(host_tp, hapticNoWait()) {
    EXPECT_TRUE(haptic.open().ok());
    EXPECT_TRUE(haptic.configure().ok());
    EXPECT_TRUE(haptic.start().ok());
    device.poll();
  }
  Status cycle(const HapticCommand& c = HapticCommand{}) {
    const Status s = haptic.read(state);
    (void)haptic.write(c);
    device.poll();
    return s;
  }
  LoopbackBus bus;
  LoopbackTransport host_tp, dev_tp;
  Gremlin gremlin;
  PointMassHaptic plant;
  HapticDevice device;
  CanHaptic haptic;
  HapticState state;
};

TEST(CanHaptic, RoundTripForceMovesHandleAndStateMatches) {
  HapticRig rig;
  rig.plant.buttons = kButtonUser;
  HapticCommand c;
  c.enable = true;
  c.force = Eigen::Vector3d(2.0, 0.0, -1.0);
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(rig.cycle(c).ok()) << k;
  ASSERT_TRUE(rig.haptic.read(rig.state).ok());
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(rig.state.position[i], rig.plant.p[i], 1e-6);
  EXPECT_GT(rig.state.linear_velocity.x(), 0.0);
  EXPECT_LT(rig.state.linear_velocity.z(), 0.0);
  EXPECT_EQ(rig.state.mode, HapticMode::kForce);
  EXPECT_EQ(rig.state.buttons, kButtonUser);
  EXPECT_NEAR(
      (rig.state.rotation.transpose() * rig.state.rotation - Eigen::Matrix3d::Identity()).norm(),
      0.0, 1e-6);
  EXPECT_NEAR(rig.state.gripper_angle, rig.plant.gripper, 1e-6);
}

TEST(CanHaptic, SaturatesToLimitsAndRejectsNaN) {
  HapticRig rig;
  HapticCommand c;
  c.enable = true;
  c.force = Eigen::Vector3d(30.0, 40.0, 0.0);  // 50 N -> 12 N
  c.gripper_force = 20.0;
  ASSERT_TRUE(rig.cycle(c).ok());
  ASSERT_TRUE(rig.haptic.read(rig.state).ok());
  EXPECT_TRUE(rig.state.saturated);
  EXPECT_EQ(rig.haptic.counters().saturated_commands, 1u);
  c.force.x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(rig.haptic.write(c).code(), StatusCode::kInvalidArgument);
  rig.device.poll();
  EXPECT_EQ(rig.plant.mode, HapticDeviceMode::kIdle) << "forces off on a bad command";
}

TEST(CanHaptic, MissingFramesLatchUntilResetAndNoAllocation) {
  GremlinConfig g;
  g.drop_burst = {20, 10};
  HapticRig rig(g);
  HapticCommand c;
  c.enable = true;
  bimanual::rt::AllocationScope scope;
  int fault_at = -1;
  for (int k = 0; k < 60; ++k) {
    const Status s = rig.cycle(c);
    if (fault_at < 0 && s.code() == StatusCode::kFault) fault_at = k;
  }
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_EQ(fault_at, 22);  // reads 20, 21, 22 miss
  EXPECT_TRUE(rig.haptic.faulted());
  EXPECT_EQ(rig.plant.mode, HapticDeviceMode::kBrake) << "brake while latched";
  ASSERT_TRUE(rig.haptic.reset().ok());
  (void)rig.cycle(c);
  EXPECT_TRUE(rig.cycle(c).ok());
}

}  // namespace
}  // namespace bimanual::hal::can

namespace bimanual::hal::can {
namespace {

// Deferred replies (several devices on one plant stepped in lockstep, device.hpp): poll() takes
// one command and leaves the rest queued; nothing is sent before reply().
TEST(CanDevice, DeferredReplyAnswersOnlyWhenTheOwnerSaysSo) {
  LoopbackBus bus;
  LoopbackTransport host(bus), dev(bus);
  DoubleIntegratorArm plant;
  ArmDevice device(dev, plant, 1);
  device.setDeferredReply(true);
  for (std::uint16_t seq = 1; seq <= 2; ++seq) {
    ArmCommandMsg m;
    m.mode = ArmCommandMode::kTorque;
    m.sequence = seq;
    m.tau[0] = seq;
    CanFrame f;
    ASSERT_EQ(encode(m, 1, f), CodecStatus::kOk);
    ASSERT_TRUE(host.send(f).ok());
  }
  CanFrame out;
  for (std::uint16_t seq = 1; seq <= 2; ++seq) {
    EXPECT_EQ(device.poll(), 1) << "one command per poll";
    EXPECT_TRUE(device.replyPending());
    EXPECT_EQ(host.receive(out), RxResult::kEmpty) << "nothing sent before reply()";
    EXPECT_EQ(device.poll(), 0) << "nothing read while a reply is pending";
    EXPECT_DOUBLE_EQ(plant.tau[0], seq) << "the plant got this cycle's command";
    device.reply();
    EXPECT_FALSE(device.replyPending());
    ArmStateKinematicsMsg k;
    ArmStateDynamicsMsg d;
    ASSERT_EQ(host.receive(out), RxResult::kFrame);
    ASSERT_EQ(decode(out, 1, k), CodecStatus::kOk);
    ASSERT_EQ(host.receive(out), RxResult::kFrame);
    ASSERT_EQ(decode(out, 1, d), CodecStatus::kOk);
    EXPECT_EQ(k.sequence, seq);
    EXPECT_EQ(d.command_sequence_echo, seq);
  }
  EXPECT_EQ(device.counters().commands_accepted, 2u);
  EXPECT_EQ(device.counters().states_sent, 2u);
}

TEST(CanDevice, DeferredHapticReplyEchoesItsCommand) {
  LoopbackBus bus;
  LoopbackTransport host(bus), dev(bus);
  PointMassHaptic plant;
  HapticDevice device(dev, plant, 2);
  device.setDeferredReply(true);
  HapticCommandMsg m;
  m.mode = HapticCommandMode::kForce;
  m.sequence = 7;
  CanFrame f, out;
  ASSERT_EQ(encode(m, 2, f), CodecStatus::kOk);
  ASSERT_TRUE(host.send(f).ok());
  EXPECT_EQ(device.poll(), 1);
  EXPECT_EQ(host.receive(out), RxResult::kEmpty);
  device.reply();
  HapticStateMsg s;
  ASSERT_EQ(host.receive(out), RxResult::kFrame);
  ASSERT_EQ(decode(out, 2, s), CodecStatus::kOk);
  EXPECT_EQ(s.command_sequence_echo, 7);
  EXPECT_EQ(s.mode, HapticDeviceMode::kForce);
}

}  // namespace
}  // namespace bimanual::hal::can
