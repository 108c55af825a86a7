// The shipped system configuration loads with every part, and a bad operator part is refused with
// the file, line and key named.
#include "bimanual/firmware/config/system_config.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "temp_dir.hpp"
#include "test_paths.hpp"

namespace bimanual::firmware {
namespace {

TEST(SystemConfig, ShippedConfigurationLoadsTheOperatorPart) {
  const SystemConfig c = loadSystemConfig(test::sourcePath("config/bimanual.yaml"));
  for (const auto& d : c.op.device) {
    EXPECT_EQ(d.translation, op::CommandMode::kTwist);
    EXPECT_EQ(d.rotation, op::CommandMode::kTwist);
    EXPECT_EQ(d.rate_linear, 2.0);
  }
  EXPECT_EQ(c.op.bimanual_device, 1);
  EXPECT_EQ(c.op.feedback.centring_linear, 200.0);
  EXPECT_EQ(c.op.feedback.round_trip_delay, 0.0);
  EXPECT_EQ(c.op.feedback.max_force, 12.0);
  EXPECT_EQ(c.op.dt, c.loop.period);
  EXPECT_EQ(c.remote.max_age, 0.1);  // operator.yaml remote_devices
  EXPECT_EQ(c.remote.feedback_every, 5);
}

TEST(SystemConfig, TheSecuritySectionNamesTheSiteFolderOrNothing) {
  EXPECT_EQ(loadSystemConfig(test::sourcePath("config/bimanual.yaml")).security_directory, "");
  EXPECT_EQ(loadSecurityDirectory(test::sourcePath("config/bimanual.yaml")), "");
  const test::TempDir dir("system_security");
  const std::string path = dir.file("system.yaml");
  std::ofstream(path) << "security:\n  directory: site\n";
  EXPECT_EQ(loadSecurityDirectory(path), dir.file("site"));  // relative to the file
  std::ofstream(path, std::ios::trunc) << "security:\n  dir: /etc/bimanual/security\n";
  try {
    (void)loadSecurityDirectory(path);
    ADD_FAILURE() << "an unknown key in security was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("dir"), std::string::npos) << e.what();
  }
}

TEST(SystemConfig, RobotLumpedJointsHoldSideBranchJoints) {
  RobotConfig r;
  readRobotDescription(ConfigNode::loadString(
                           "urdf: hand.urdf\nlumped_joints: {f1: 0.02, f2: -0.5}\n", "robot.yaml"),
                       "/site/robot.yaml", r);
  EXPECT_EQ(r.urdf_path, "/site/hand.urdf");
  ASSERT_EQ(r.lumped_joints.size(), 2u);
  EXPECT_EQ(r.lumped_joints[0].name, "f1");
  EXPECT_EQ(r.lumped_joints[0].position, 0.02);
  EXPECT_EQ(r.lumped_joints[1].position, -0.5);
  const auto error = [](const std::string& yaml) {
    RobotConfig bad;
    try {
      readRobotDescription(ConfigNode::loadString(yaml, "robot.yaml"), "robot.yaml", bad);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("lumped_joints: [f1, 0.02]\n").find("expected a mapping of joint name: position"),
            std::string::npos);
  EXPECT_NE(error("lumped_joints: {f1: wide}\n").find("f1"), std::string::npos);
  EXPECT_NE(error("lumped_joints: {f1: 9}\n").find("f1"), std::string::npos);
}

std::string errorOf(const std::string& yaml) {
  const test::TempDir dir("system_config");
  const std::string path = dir.file("operator_bad.yaml");
  {
    std::ofstream out(path);
    out << yaml;
  }
  try {
    op::OperatorConfig c;
    readOperatorConfig(ConfigNode::loadFile(path).child("operator"), c);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(SystemConfig, BadOperatorValuesNameTheFileLineAndKey) {
  std::string e = errorOf("operator:\n  devices:\n    left: {translation: velocity}\n");
  EXPECT_NE(e.find("operator_bad.yaml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("'pose' or 'twist'"), std::string::npos) << e;
  e = errorOf("operator:\n  feedback: {round_trip_delay: -0.1}\n");
  EXPECT_NE(e.find("round_trip_delay"), std::string::npos) << e;
  e = errorOf("operator:\n  feedback: {centring: 3}\n");
  EXPECT_NE(e.find("centring"), std::string::npos) << e;
  e = errorOf("operator:\n  bimanual_device: 2\n");
  EXPECT_NE(e.find("bimanual_device"), std::string::npos) << e;
}

TEST(SystemConfig, BadRemoteDeviceValuesNameTheKey) {
  const test::TempDir dir("system_config");
  const auto errorIn = [&](const std::string& yaml) -> std::string {
    const std::string path = dir.file("remote_bad.yaml");
    std::ofstream(path) << yaml;
    try {
      RemoteHapticConfig c;
      readRemoteConfig(ConfigNode::loadFile(path).child("remote_devices"), c);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  std::string e = errorIn("remote_devices: {max_age: 0}\n");
  EXPECT_NE(e.find("max_age"), std::string::npos) << e;
  e = errorIn("remote_devices: {max_age: 0.1, timeout: 3}\n");
  EXPECT_NE(e.find("timeout"), std::string::npos) << e;
  e = errorIn("remote_devices: {feedback_every: 0}\n");
  EXPECT_NE(e.find("feedback_every"), std::string::npos) << e;
}

}  // namespace
}  // namespace bimanual::firmware
