// SimHaptic, the simulated Sigma.7 behind the HAL: held by the scripted hand, force feedback moves
// the device against the hand and saturates, its transport delay lines delay commands and states
// by whole steps, and it follows the scripted hand and buttons.
#include "bimanual/sim_hal/devices/sim_haptic.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "bimanual/firmware/alloc_probe/alloc_probe.hpp"
#include "bimanual/sim_hal/world/script.hpp"
#include "sim_test_util.hpp"

namespace bimanual::sim {
namespace {

SimConfig hapticWorldConfig() {
  SimConfig c = test::baseConfig();
  c.pad_mode = PadMode::kFreePads;  // no arms needed here
  c.box_enabled = false;
  c.table.enabled = false;
  return c;
}

// The hand holds the device at the origin; a rendered force pushes the device against the hand
// spring: it moves by F / k_hand, and back when forces are off.
TEST(SimHaptic, ForceFeedbackMovesTheDeviceAgainstTheHand) {
  SimConfig c = hapticWorldConfig();
  auto w = test::makeWorld(c);
  ASSERT_TRUE(w);
  SimHaptic dev(*w, 0);
  ASSERT_TRUE(dev.open() && dev.configure() && dev.start());
  hal::HapticCommand cmd;
  cmd.enable = true;
  cmd.force = Eigen::Vector3d(3.0, 0.0, 0.0);
  hal::HapticState s;
  {
    rt::AllocationScope scope;
    for (int k = 0; k < 2000; ++k) {
      ASSERT_TRUE(dev.write(cmd));
      rt::pauseAllocationCounter();  // the plant (ODE) is measured in bench_sim
      w->step();
      rt::resumeAllocationCounter();
      ASSERT_TRUE(dev.read(s));
    }
    EXPECT_EQ(scope.count(), 0u);  // SimHaptic read/write and the device model
  }
  EXPECT_EQ(s.mode, hal::HapticMode::kForce);
  EXPECT_NEAR(s.position.x(), 3.0 / c.haptic.hand_stiffness, 1e-4);
  EXPECT_NEAR(w->device(0).handForce().x(), -3.0, 1e-2);
  // Saturation to the Sigma.7 software limits.
  cmd.force = Eigen::Vector3d(0.0, 0.0, 100.0);
  ASSERT_TRUE(dev.write(cmd));
  w->step();
  ASSERT_TRUE(dev.read(s));
  EXPECT_TRUE(s.saturated);
  // Forces off: the device returns to the hand.
  cmd.enable = false;
  for (int k = 0; k < 2000; ++k) {
    ASSERT_TRUE(dev.write(cmd));
    w->step();
  }
  ASSERT_TRUE(dev.read(s));
  EXPECT_EQ(s.mode, hal::HapticMode::kIdle);
  EXPECT_LT(s.position.norm(), 1e-4);
  // NaN is rejected with a reason.
  cmd.force.x() = std::numeric_limits<double>::quiet_NaN();
  const hal::Status st = dev.write(cmd);
  EXPECT_EQ(st.code(), hal::StatusCode::kInvalidArgument);
}

// The transport delays: a force written at step k reaches the handle feedback_delay later, and
// read() returns the handle's state of command_delay ago.
TEST(SimHaptic, DelayLinesDelayCommandsAndStatesByWholeSteps) {
  SimConfig c = hapticWorldConfig();
  c.haptic.feedback_delay = 0.010;
  c.haptic.command_delay = 0.020;
  auto w = test::makeWorld(c);
  ASSERT_TRUE(w);
  SimHaptic dev(*w, 0);
  ASSERT_TRUE(dev.open() && dev.configure() && dev.start());
  EXPECT_EQ(dev.feedbackDelaySteps(), 10);
  EXPECT_EQ(dev.commandDelaySteps(), 20);
  hal::HapticCommand cmd;
  cmd.enable = true;
  cmd.force = Eigen::Vector3d(3.0, 0.0, 0.0);
  std::vector<double> truth_x, read_x;
  truth_x.reserve(200);
  read_x.reserve(200);
  hal::HapticState s;
  rt::AllocationScope scope;
  for (int k = 0; k < 200; ++k) {
    ASSERT_TRUE(dev.read(s));
    read_x.push_back(s.position.x());
    truth_x.push_back(w->device(0).state().x.x());
    ASSERT_TRUE(dev.write(cmd));
    rt::pauseAllocationCounter();
    w->step();
    rt::resumeAllocationCounter();
    if (k == 9) {
      EXPECT_EQ(w->device(0).state().x.x(), 0.0) << "the force acted too early";
    }
  }
  EXPECT_EQ(scope.count(), 0u);  // the delay lines are fixed rings
  EXPECT_GT(truth_x[12], 0.0) << "the force never acted";
  for (std::size_t k = 20; k < read_x.size(); ++k) {
    EXPECT_EQ(read_x[k], truth_x[k - 20]) << "step " << k;
  }
}

TEST(SimHaptic, DeviceFollowsTheScriptedHandAndButtons) {
  SimConfig c = hapticWorldConfig();
  auto w = test::makeWorld(c);
  ASSERT_TRUE(w);
  w->setRemoteScript(RemoteOperatorScript::parse(test::kRemoteScript, "remote.txt"));
  SimHaptic left(*w, 0);
  ASSERT_TRUE(left.open() && left.configure() && left.start());
  hal::HapticState s;
  hal::HapticCommand off;
  for (int k = 0; k < 600; ++k) {
    ASSERT_TRUE(left.write(off));
    w->step();
  }
  ASSERT_TRUE(left.read(s));
  EXPECT_EQ(s.buttons, hal::kButtonUser);
  // The hand moves at 0.02 m/s; the device lags it by about (b_dev / k_hand) * v.
  EXPECT_NEAR(s.position.x(), 0.012, 1e-3);
  EXPECT_NEAR(s.linear_velocity.x(), 0.02, 2e-3);
  for (int k = 0; k < 1400; ++k) {
    ASSERT_TRUE(left.write(off));
    w->step();
  }
  ASSERT_TRUE(left.read(s));
  EXPECT_NEAR(s.position.x(), 0.02, 2e-4);
  EXPECT_NEAR(s.gripper_angle, 0.3, 1e-2);
  EXPECT_NEAR(Eigen::AngleAxisd(s.rotation).angle(), 0.5, 1e-2);
  EXPECT_EQ(s.missed_cycles, 0u);
}

}  // namespace
}  // namespace bimanual::sim
