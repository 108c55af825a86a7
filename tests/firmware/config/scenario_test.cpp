// The scenario loader builds the run's whole simulation (Scenario::sim): sim.yaml, then the
// system's robot and step and the scenario's object, stack, fixtures, seed, mismatch and scripts.
// A value of sim.yaml the run replaces without a scenario key for it is reported with the file,
// line and key when the file sets another value (Scenario::overrides); the shipped scenarios have
// none.
#include "bimanual/firmware/config/scenario.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "temp_dir.hpp"
#include "test_paths.hpp"

namespace bimanual::firmware {
namespace {

std::string write(const test::TempDir& dir, const std::string& name, const std::string& text) {
  const std::string path = dir.file(name);
  std::ofstream(path) << text;
  return path;
}

// A system configuration in `dir` with its own sim.yaml (`sim_yaml`), the shipped parts otherwise.
void writeSystem(const test::TempDir& dir, const std::string& sim_yaml) {
  write(dir, "bimanual.yaml",
        "robot:\n  urdf: " + test::pandaUrdf() +
            "\n  right_base: {position: [0.0, -0.6, 0.0]}\n"
            "parts:\n  seiko: " +
            test::sourcePath("config/seiko.yaml") +
            "\n  fic: " + test::sourcePath("config/fic.yaml") +
            "\n  operator: " + test::sourcePath("config/operator.yaml") + "\n  sim: sim.yaml\n");
  write(dir, "sim.yaml", sim_yaml);
}

bool anyContains(const std::vector<std::string>& notes, const std::string& text) {
  for (const auto& n : notes) {
    if (n.find(text) != std::string::npos) return true;
  }
  return false;
}

std::string joined(const std::vector<std::string>& notes) {
  std::string all;
  for (const auto& n : notes) all += n + "\n";
  return all;
}

TEST(ScenarioSimulation, ShippedScenariosBuildTheirSimulationWithoutOverrides) {
  int scenarios = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(test::sourcePath("config/scenarios"))) {
    if (entry.path().extension() != ".yaml") continue;
    ++scenarios;
    const Scenario s = loadScenario(entry.path().string());
    EXPECT_TRUE(s.overrides.empty()) << entry.path() << ":\n" << joined(s.overrides);
    EXPECT_EQ(s.sim.dt, s.system.loop.period);
    EXPECT_EQ(s.sim.urdf_path, s.system.robot.urdf_path);
    EXPECT_TRUE(s.sim.box_enabled);
    EXPECT_EQ(s.sim.box.mass, s.object.mass);
    EXPECT_EQ(s.sim.box.position, s.object.position);
    EXPECT_EQ(s.sim.extra_boxes.size(), s.stack.size());
    EXPECT_EQ(s.sim.seed, 1u);
    // Read from config/sim.yaml, which says true (FCI-like), no longer forced by the run.
    EXPECT_TRUE(s.sim.arms[0].compensates_gravity && s.sim.arms[1].compensates_gravity);
  }
  EXPECT_GE(scenarios, 7);
}

TEST(ScenarioSimulation, TheScenariosKeysReachTheSimulation) {
  const test::TempDir dir("scenario");
  writeSystem(dir, "sim: {seed: 3, mismatch: {mass_fraction: 0.1}}\n");
  const Scenario s = loadScenario(write(dir, "s.yaml",
                                        "name: keys\nduration_s: 1\nsystem: bimanual.yaml\n"
                                        "seed: 5\nremote_operator: ops/r.op\nmodel_mismatch: true\n"
                                        "mismatch_fraction: 0.3\nobject: {table: false}\n"
                                        "fixtures: [{size: [0.1, 0.1, 0.03]}]\n"));
  EXPECT_EQ(s.sim.seed, 5u);  // a scenario key: not reported
  EXPECT_EQ(s.sim.remote_script, dir.path() + "/ops/r.op");
  EXPECT_TRUE(s.sim.local_script.empty());
  EXPECT_TRUE(s.sim.mismatch.enabled);
  EXPECT_EQ(s.sim.mismatch.mass_fraction, 0.3);
  EXPECT_EQ(s.sim.mismatch.com_fraction, 0.3);
  EXPECT_FALSE(s.sim.table.enabled);
  ASSERT_EQ(s.sim.fixtures.size(), 1u);
  EXPECT_EQ(s.sim.fixtures[0].position, Vector3(0.5, -0.3, 0.25));  // the scenario's default
  EXPECT_EQ(s.sim.fixtures[0].mu, 0.3);
  EXPECT_TRUE(s.overrides.empty()) << joined(s.overrides);
}

TEST(ScenarioSimulation, AScenariosRobotDescriptionReachesTheModelAndTheSimulation) {
  const test::TempDir dir("scenario");
  writeSystem(dir, "sim: {}\n");
  const Scenario s = loadScenario(
      write(dir, "s.yaml",
            "name: hand\nduration_s: 1\nsystem: bimanual.yaml\nrobot:\n  urdf: robots/hand.urdf\n"
            "  hand_frame: tcp\n  lumped_joints: {finger: 0.01}\n"));
  EXPECT_EQ(s.system.robot.urdf_path, dir.path() + "/robots/hand.urdf");  // the scenario's folder
  EXPECT_EQ(s.system.robot.hand_frame, "tcp");
  EXPECT_EQ(s.system.robot.base_link, "panda_link0");  // the system's
  EXPECT_EQ(s.system.robot.X_W_base_right.p.y(), -0.6);
  EXPECT_EQ(s.sim.urdf_path, s.system.robot.urdf_path);
  EXPECT_EQ(s.sim.hand_frame, "tcp");
  ASSERT_EQ(s.sim.lumped_joints.size(), 1u);
  EXPECT_EQ(s.sim.lumped_joints[0].name, "finger");
  try {
    (void)loadScenario(write(dir, "bad.yaml",
                             "name: bad\nduration_s: 1\nsystem: bimanual.yaml\n"
                             "robot: {right_base: {position: [0, -1, 0]}}\n"));
    ADD_FAILURE() << "a scenario moved the system's bases";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("right_base"), std::string::npos) << e.what();
  }
}

TEST(ScenarioSimulation, ValuesOfSimYamlTheRunReplacesAreReported) {
  const test::TempDir dir("scenario");
  writeSystem(dir,
              "sim:\n"
              "  dt: 0.002\n"
              "  hand_frame: panda_link8\n"
              "  gravity: [0.0, 0.0, -9.81]\n"  // as the system's: no note
              "  arm_spacing: 0.5\n"
              "  box: {enabled: false, yaw: 0.1}\n"
              "  arms:\n"
              "    left: {compensates_gravity: false}\n"
              "    right: {compensates_gravity: false}\n");
  const Scenario s =
      loadScenario(write(dir, "s.yaml", "name: notes\nduration_s: 1\nsystem: bimanual.yaml\n"));
  const std::string all = joined(s.overrides);
  EXPECT_EQ(s.overrides.size(), 5u) << all;
  EXPECT_TRUE(anyContains(s.overrides,
                          "sim.yaml:2:7: sim.dt: 0.002 is overridden by 0.001 "
                          "(loop.period_s of "))
      << all;
  EXPECT_TRUE(anyContains(s.overrides,
                          "sim.yaml:3:15: sim.hand_frame: 'panda_link8' is "
                          "overridden by 'panda_pad_contact'"))
      << all;
  EXPECT_TRUE(anyContains(s.overrides, "sim.arm_spacing: 0.5 is overridden by 0.6")) << all;
  EXPECT_TRUE(anyContains(s.overrides, "sim.box.enabled: false is overridden by true")) << all;
  EXPECT_TRUE(anyContains(s.overrides, "sim.box.yaw: 0.1 is overridden by 0")) << all;
  EXPECT_FALSE(anyContains(s.overrides, "gravity")) << all;
  EXPECT_EQ(s.sim.dt, 0.001);
  EXPECT_EQ(s.sim.hand_frame, "panda_pad_contact");
  EXPECT_TRUE(s.sim.box_enabled);
  // Not replaced: the run simulates what sim.yaml says.
  EXPECT_FALSE(s.sim.arms[0].compensates_gravity || s.sim.arms[1].compensates_gravity);
}

TEST(ScenarioSimulation, ABadSimYamlIsNamedWithItsLine) {
  const test::TempDir dir("scenario");
  writeSystem(dir, "sim:\n  box: {mass: 0}\n");
  try {
    loadScenario(write(dir, "s.yaml", "name: bad\nduration_s: 1\nsystem: bimanual.yaml\n"));
    FAIL() << "loaded";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sim.yaml:2:15: sim.box.mass: must be > 0"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace bimanual::firmware
