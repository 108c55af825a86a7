// Operator scripts: parsing, evaluation, clear errors naming the line; the local operator's wrench
// on the box; the YAML configuration reader (the simulated Sigma.7s: tests/sim_hal/devices).
#include <gtest/gtest.h>

#include <fstream>
#include <limits>
#include <vector>

#include "bimanual/firmware/alloc_probe/alloc_probe.hpp"
#include "bimanual/sim_hal/world/config.hpp"
#include "bimanual/sim_hal/world/script.hpp"
#include "error_of.hpp"
#include "sim_test_util.hpp"
#include "temp_dir.hpp"

namespace bimanual::sim {
namespace {

TEST(SimScripts, RemoteScriptInterpolatesPosesTwistsAndButtons) {
  const RemoteOperatorScript s = RemoteOperatorScript::parse(test::kRemoteScript, "remote.txt");
  HandSample h = s.at(0, 0.5);
  EXPECT_NEAR(h.pose.position.x(), 0.01, 1e-12);
  EXPECT_NEAR(h.linear_velocity.x(), 0.02, 1e-12);
  EXPECT_NEAR(h.pose.gripper, 0.2, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(h.pose.rotation).angle(), 0.25, 1e-9);
  EXPECT_EQ(h.buttons, hal::kButtonUser);
  EXPECT_EQ(s.at(0, 0.9).buttons, 0u);
  EXPECT_NEAR(s.at(0, 3.0).pose.position.x(), 0.02, 1e-12);  // holds the last pose
  EXPECT_NEAR(s.at(1, 1.5).pose.position.y(), 0.005, 1e-12);
  EXPECT_NEAR(s.at(1, 5.0).pose.position.y(), 0.01, 1e-12);  // twist ended by hold at 2.0
  EXPECT_EQ(s.at(1, 5.0).linear_velocity.norm(), 0.0);
  EXPECT_EQ(s.modeAt(1.0), nullptr);
  ASSERT_NE(s.modeAt(1.6), nullptr);
  EXPECT_STREQ(s.modeAt(1.6), "bimanual");
  {
    rt::AllocationScope scope;
    double sum = 0.0;
    for (int k = 0; k < 1000; ++k) sum += s.at(k % 2, k * 0.003).pose.position.x();
    EXPECT_EQ(scope.count(), 0u);
    EXPECT_GT(sum, 0.0);
  }
}

struct BadCase {
  const char* text;
  const char* expect;  // substring of the error
};

TEST(SimScripts, MalformedRemoteScriptsNameTheLine) {
  const BadCase cases[] = {
      {"0 pose left 0 0 0 0 0 0\n1 pose left 0 0 x 0 0 0\n", "remote.txt:line 2: field 'z'"},
      {"# c\n\n0 jump left\n", "remote.txt:line 3: unknown command 'jump'"},
      {"0 pose middle 0 0 0 0 0 0\n", "remote.txt:line 1: command 'pose' needs a device"},
      {"1 pose left 0 0 0 0 0 0\n0.5 pose left 0 0 0 0 0 0\n", "line 2: time 0.5 is earlier"},
      {"0 twist left 0 0 0 0 0 0\n1 pose left 0 0 0 0 0 0\n",
       "line 2: a pose may not directly follow a twist (line 1)"},
      {"-1 pose left 0 0 0 0 0 0\n", "line 1: time '-1'"},
      {"0 pose left 0 0 0 0 0\n", "line 1: expected '<time> pose"},
      {"0 button left user sideways\n", "line 1: expected '<time> button"},
      {"0 pose left 0 0 0 0 0 0 2.0\n", "line 1: gripper angle"},
      {"0 pose left 0 0 nan 0 0 0\n", "line 1: field 'z' is not a finite number"},
      // Found by fuzz_script_remote: a 1e308 m pose made the segment's velocity infinite.
      {"0 pose left 0 0 0 0 0 0\n1 pose left 0 -1e308 0 0 0 0\n",
       "line 2: field 'y' must be within +-1 m, got '-1e308'"},
      {"0 twist left 11 0 0 0 0 0\n", "line 1: field 'vx' must be within +-10 m/s"},
      {"0 pose left 0 0 0 0 0 0\n5e-324 pose left 0 0 0.1 0 0 0\n",
       "line 2: keyframes less than 1 ms apart"},
      {"0 pose left 0 0 0 0 0 0\n5.1234 pose left 0 0 0.1 0 0 0\n5.1243 pose left 0 0 0 0 0 0\n",
       "line 3: keyframes less than 1 ms apart"},
      {"1e9 pose left 0 0 0 0 0 0\n", "line 1: time '1e9' is not a number in [0, 86400] (s)"},
  };
  for (const BadCase& c : cases) {
    const std::string error =
        bimanual::test::errorOf([&] { (void)RemoteOperatorScript::parse(c.text, "remote.txt"); });
    EXPECT_NE(error.find(c.expect), std::string::npos) << c.text << " got: " << error;
  }
}

// Keyframes exactly 1 ms apart are accepted although their doubles differ by a hair less (found by
// bimanual_campaign's push scripts).
TEST(SimScripts, KeyframesOneMillisecondApartAreAccepted) {
  EXPECT_NO_THROW((void)LocalOperatorScript::parse("5.123 force 1 0 0\n5.124 off\n", "local.txt"));
  EXPECT_NO_THROW((void)RemoteOperatorScript::parse(
      "86399.998 pose left 0 0 0 0 0 0\n86399.999 pose left 0 0 0.01 0 0 0\n", "remote.txt"));
}

TEST(SimScripts, LocalScriptForceRampAndSpring) {
  const LocalOperatorScript s = LocalOperatorScript::parse(
      "0 force 0 0 0\n1 force 10 0 0 0 0 1\n2 spring 0.5 -0.3 0.3 200 20\n3 spring 0.6 -0.3 0.3 "
      "200 20\n4 off\n",
      "local.txt");
  EXPECT_NEAR(s.at(0.5).force_W.x(), 5.0, 1e-12);
  EXPECT_NEAR(s.at(0.5).torque_W.z(), 0.5, 1e-12);
  EXPECT_NEAR(s.at(1.5).force_W.x(), 10.0, 1e-12);  // holds until the next kind
  const ObjectAction a = s.at(2.5);
  EXPECT_TRUE(a.spring);
  EXPECT_NEAR(a.target_W.x(), 0.55, 1e-12);
  EXPECT_NEAR(a.target_velocity_W.x(), 0.1, 1e-12);
  EXPECT_NEAR(a.springForce(Vector3(0.5, -0.3, 0.3), Vector3::Zero()).x(), 200 * 0.05 + 20 * 0.1,
              1e-9);
  EXPECT_FALSE(s.at(4.5).spring);
  EXPECT_EQ(s.at(4.5).force_W.norm(), 0.0);
}

TEST(SimScripts, MalformedLocalScriptsNameTheLine) {
  const BadCase cases[] = {
      {"0 force 1 2\n", "local.txt:line 1: expected '<time> force"},
      {"0 off\n0 spring 0 0 0 -5 1\n", "local.txt:line 2: spring stiffness"},
      {"0 off\n\n# x\n1 push 1 2 3\n", "local.txt:line 4: unknown command 'push'"},
      {"2 off\n1 off\n", "local.txt:line 2: time 1 is earlier"},
      {"0 force 1 2 abc\n", "local.txt:line 1: field 'fz'"},
      {"0 force 2e4 0 0\n", "local.txt:line 1: field 'fx' must be within +-10000 N"},
      {"0 spring 0 0 0 1e7 1\n", "local.txt:line 1: field 'stiffness' must be within +-1e+06 N/m"},
  };
  for (const BadCase& c : cases) {
    const std::string error =
        bimanual::test::errorOf([&] { (void)LocalOperatorScript::parse(c.text, "local.txt"); });
    EXPECT_NE(error.find(c.expect), std::string::npos) << c.text << " got: " << error;
  }
  EXPECT_EQ(
      bimanual::test::errorOf([] { (void)LocalOperatorScript::load("/nonexistent/local.txt"); }),
      "/nonexistent/local.txt: cannot open local operator script");
}

// The world checks the delay against the step it runs at: 0.2 s fits 250 steps of 1 ms, not of
// 0.5 ms (a scenario sets dt to the loop period after the file was read).
TEST(SimConfigFile, HapticDelayIsCheckedAgainstTheWorldsStep) {
  SimConfig c = test::baseConfig();
  c.haptic.feedback_delay = 0.2;
  EXPECT_NO_THROW((void)SimWorld::create(c));
  c.dt = 0.0005;
  const std::string error = bimanual::test::errorOf([&] { (void)SimWorld::create(c); });
  EXPECT_NE(error.find("haptic.command_delay/feedback_delay"), std::string::npos) << error;
}

TEST(SimWorldLocalOperator, ForceProfileAcceleratesTheBox) {
  SimConfig c = test::baseConfig();
  c.pad_mode = PadMode::kFreePads;
  c.table.enabled = false;
  c.floor_enabled = false;
  c.gravity.setZero();
  c.box.position = Vector3(2.0, 2.0, 2.0);
  auto w = test::makeWorld(c);
  ASSERT_TRUE(w);
  w->setLocalScript(LocalOperatorScript::parse("0 force 6 0 0\n", "local.txt"));
  for (int k = 0; k < 1000; ++k) w->step();
  EXPECT_NEAR(w->boxLinearVelocity().x(), 6.0 / 3.0 * 1.0, 1e-9);
  EXPECT_NEAR(w->localOperatorForce().x(), 6.0, 1e-12);
}

}  // namespace
}  // namespace bimanual::sim
