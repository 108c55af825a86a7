// The page's scene: the static part from the scenario the firmware runs, and each frame's links
// placed by the controller's own model at the measured joint angles.
#include "bimanual/host_tools/console/scene.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "bimanual/control/model/algorithms.hpp"
#include "test_paths.hpp"

namespace bimanual::console {
namespace {

using nlohmann::json;

firmware::Scenario boxTranslation() {
  return firmware::loadScenario(test::sourcePath("config/scenarios/box_translation.yaml"));
}

TEST(ConsoleScene, SceneComesFromTheScenario) {
  const firmware::Scenario scenario = boxTranslation();
  const Scene scene(scenario);
  const json s = json::parse(scene.sceneJson());
  EXPECT_EQ(s["type"], "scene");
  EXPECT_EQ(s["scenario"], scenario.name);
  EXPECT_EQ(s["joints"], 7);
  EXPECT_DOUBLE_EQ(s["object_size"][1].get<double>(), scenario.object.size.y());
  EXPECT_DOUBLE_EQ(s["bases"][1][1].get<double>(), scenario.system.robot.X_W_base_right.p.y());
  EXPECT_DOUBLE_EQ(s["tau_actuator"][0].get<double>(), 87.0);  // the Panda's, from the URDF
  EXPECT_DOUBLE_EQ(s["torque_limit_ratio"][1].get<double>(),
                   scenario.system.seiko.torque_limit_ratio(1));
  ASSERT_TRUE(s.contains("table"));
  EXPECT_DOUBLE_EQ(s["table"]["size"][0].get<double>(), scenario.sim.table.size.x());
  // The operator mapping the page's handles need (eq. 6), from operator.yaml.
  const json& dev = s["devices"];
  EXPECT_EQ(dev["bimanual_device"], 1);
  EXPECT_EQ(dev["mapping"][1]["translation"], "twist");
  EXPECT_DOUBLE_EQ(dev["mapping"][1]["rate_linear"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(dev["workspace_radius"].get<double>(), 0.075);
  EXPECT_DOUBLE_EQ(dev["max_age"].get<double>(), 0.1);
}

TEST(ConsoleScene, FrameCarriesTheRemoteDevicesFeedbackInW) {
  const Scene scene(boxTranslation());
  Snapshot snap;
  auto& fb = snap.feedback[1];
  fb.hand = 1;
  fb.link = 3;
  fb.force_D[0] = 2.5;  // D is aligned with W in operator.yaml
  snap.have_feedback[1] = true;
  const json f = json::parse(scene.frameJson(snap, "{}"));
  ASSERT_TRUE(f.contains("devices"));
  EXPECT_TRUE(f["devices"][0].is_null());
  EXPECT_EQ(f["devices"][1]["link"], "re-engage clutch");
  EXPECT_DOUBLE_EQ(f["devices"][1]["force_W"][0].get<double>(), 2.5);
}

TEST(ConsoleScene, FramePlacesTheLinksByTheControllersModel) {
  const Scene scene(boxTranslation());
  Snapshot snap;
  auto& a = snap.arm[1];
  a.arm = 1;
  a.mode = static_cast<std::uint8_t>(Mode::kTeleop);
  a.cycle = 42;
  const double q[7] = {0.1, -0.4, 0.2, -2.0, 0.3, 1.7, 0.5};
  for (int j = 0; j < 7; ++j) {
    a.q[j] = q[j];
    a.tau_measured[j] = 1.0 + j;
    a.tau_limit[j] = 87.0;
  }
  a.position_hand_commanded_W[0] = 0.61;
  a.orientation_hand_commanded_W[0] = 1.0;
  a.position_hand_adapted_W[2] = 0.33;
  a.orientation_hand_adapted_W[3] = 1.0;
  snap.have_arm[1] = true;
  const json f = json::parse(scene.frameJson(snap, R"({"pages": 1})"));
  EXPECT_EQ(f["mode"], "teleop");
  EXPECT_EQ(f["cycle"], 42);
  ASSERT_EQ(f["arms"].size(), 1u);
  const json& arm = f["arms"][0];
  EXPECT_EQ(arm["index"], 1);
  EXPECT_DOUBLE_EQ(arm["tau"][6].get<double>(), 7.0);
  // The hand's command and SEIKO's adapted hand pose, as [x y z qw qx qy qz].
  EXPECT_DOUBLE_EQ(arm["hand_commanded"][0].get<double>(), 0.61);
  EXPECT_DOUBLE_EQ(arm["hand_commanded"][3].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(arm["hand_adapted"][2].get<double>(), 0.33);
  EXPECT_DOUBLE_EQ(arm["hand_adapted"][6].get<double>(), 1.0);

  model::ArmData d;
  hal::JointVector qv;
  for (int j = 0; j < 7; ++j) qv(j) = q[j];
  model::forwardKinematics(scene.arm(1), d, qv);
  for (int j = 0; j < 7; ++j) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(arm["joints"][j][k].get<double>(), d.X_W_joint[j].p(k), 1e-12) << j;
    }
  }
  const SE3 hand = model::framePose(scene.arm(1), d, scene.handFrame());
  EXPECT_NEAR(arm["hand"][1].get<double>(), hand.p.y(), 1e-12);
  EXPECT_EQ(f["bridge"]["pages"], 1);
  EXPECT_FALSE(f.contains("object"));  // none received yet
}

TEST(ConsoleScene, FaultsLatchUntilAnEventLeavesTheFault) {
  Snapshot snap;
  bimanual_msgs_msg_dds__Event_ e{};
  e.from_mode = static_cast<std::uint8_t>(Mode::kBimanual);
  e.to_mode = static_cast<std::uint8_t>(Mode::kFault);
  e.severity = 2;
  std::snprintf(e.text, sizeof e.text, "joint limit");
  snap.addEvent(e);
  ASSERT_EQ(snap.faults.size(), 1u);
  EXPECT_EQ(snap.faults.front(), "joint limit");
  EXPECT_EQ(snap.events.back(), "bimanual -> fault: joint limit");
  e.from_mode = static_cast<std::uint8_t>(Mode::kFault);
  e.to_mode = static_cast<std::uint8_t>(Mode::kIdle);
  e.severity = 0;
  std::snprintf(e.text, sizeof e.text, "reset");
  snap.addEvent(e);
  EXPECT_TRUE(snap.faults.empty());
}

}  // namespace
}  // namespace bimanual::console
