// The reader of config/sim.yaml (firmware/config's, the one YAML reader): the shipped file loads
// and builds a world; every key is optional over the defaults; a bad value or an unknown key is a
// ConfigError naming the file, the line, the column and the key; relative paths are the file's.
#include "bimanual/firmware/config/sim_config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "bimanual/sim_hal/world/world.hpp"
#include "temp_dir.hpp"
#include "test_paths.hpp"

namespace bimanual::firmware {
namespace {

std::string normal(const std::string& path) {
  return std::filesystem::path(path).lexically_normal().string();
}

// Writes `yaml` as `name` into `dir` and returns its path.
std::string write(const test::TempDir& dir, const std::string& name, const std::string& yaml) {
  const std::string path = dir.file(name);
  std::ofstream(path) << yaml;
  return path;
}

// The error of loading `yaml` (from a file sim.yaml in its own directory), "" when it loads.
std::string errorOf(const std::string& yaml) {
  const test::TempDir dir("sim_config");
  try {
    loadSimConfig(write(dir, "sim.yaml", yaml));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(SimConfigFile, ShippedConfigLoadsAndBuildsAWorld) {
  const sim::SimConfig c = loadSimConfig(test::sourcePath("config/sim.yaml"));
  EXPECT_EQ(normal(c.urdf_path), normal(test::pandaUrdf()));
  EXPECT_EQ(c.dt, 0.001);
  EXPECT_TRUE(c.arms[0].compensates_gravity);  // a scenario run takes it from here
  EXPECT_TRUE(c.arms[1].compensates_gravity);
  EXPECT_EQ(c.stepper.method, sim::Stepper::kDirect);
  EXPECT_EQ(c.haptic.limits.max_force, 12.0);
  EXPECT_TRUE(c.remote_script.empty());
  EXPECT_NO_THROW((void)sim::SimWorld::create(c));
}

TEST(SimConfigFile, EveryKeyIsOptionalAndTheSimSectionMayBeLeftOut) {
  const test::TempDir dir("sim_config");
  const sim::SimConfig empty = loadSimConfig(write(dir, "a.yaml", "sim: {seed: 7}\n"));
  EXPECT_EQ(empty.seed, 7u);
  EXPECT_EQ(empty.box.mass, sim::BoxConfig{}.mass);
  EXPECT_EQ(empty.contact.max_contacts_per_pair, 4);
  const sim::SimConfig bare =
      loadSimConfig(write(dir, "b.yaml", "dt: 0.002\nstepper: {method: quick, iterations: 7}\n"));
  EXPECT_EQ(bare.dt, 0.002);
  EXPECT_EQ(bare.stepper.method, sim::Stepper::kQuick);
  EXPECT_EQ(bare.stepper.iterations, 7);
}

TEST(SimConfigFile, RelativePathsAreTheFilesFolders) {
  const test::TempDir dir("sim_config");
  const std::string path = write(dir, "sim.yaml",
                                 "sim:\n  urdf: /abs/arm.urdf\n  remote_script: ops/remote.op\n"
                                 "  local_script: \"\"\n");
  const sim::SimConfig c = loadSimConfig(path);
  EXPECT_EQ(c.urdf_path, "/abs/arm.urdf");
  EXPECT_EQ(c.remote_script, dir.path() + "/ops/remote.op");
  EXPECT_TRUE(c.local_script.empty());  // empty: no script
  const sim::SimConfig defaults = loadSimConfig(write(dir, "d.yaml", "sim: {}\n"));
  EXPECT_EQ(defaults.urdf_path, normal(dir.path() + "/" + kDefaultSimUrdf));
}

TEST(SimConfigFile, BadValuesNameTheFileLineColumnAndKey) {
  std::string e = errorOf("sim:\n  box:\n    mass: -3\n");
  EXPECT_NE(e.find("sim.yaml:3:11: sim.box.mass: must be > 0"), std::string::npos) << e;
  e = errorOf("sim:\n  plant:\n    armature: [1, 2]\n");
  EXPECT_NE(e.find("sim.yaml:3:15: sim.plant.armature: expected a list of 7 numbers, got 2"),
            std::string::npos)
      << e;
  e = errorOf("sim:\n  plant:\n    armature: [0, 0, 0, -1, 0, 0, 0]\n");
  EXPECT_NE(e.find("sim.yaml:3:15: sim.plant.armature: entry 3 = -1 outside [0, inf]"),
            std::string::npos)
      << e;
  e = errorOf("sim:\n  seed: -1\n");
  EXPECT_NE(e.find("sim.yaml:2:9: sim.seed: expected a non-negative integer, got '-1'"),
            std::string::npos)
      << e;
  e = errorOf("sim:\n  pad_mode: hands\n");
  EXPECT_NE(e.find("sim.yaml:2:13: sim.pad_mode: must be 'arms' or 'free_pads'"), std::string::npos)
      << e;
  e = errorOf("sim:\n  arm_inertia: nearest\n");
  EXPECT_NE(
      e.find("sim.yaml:2:16: sim.arm_inertia: must be 'as_described' or 'nearest_consistent'"),
      std::string::npos)
      << e;
  e = errorOf("sim:\n  stepper: {method: fast}\n");
  EXPECT_NE(e.find("sim.yaml:2:21: sim.stepper.method: must be 'direct'"), std::string::npos) << e;
  e = errorOf("sim:\n  contact: {max_contacts_per_pair: 9}\n");
  EXPECT_NE(e.find("sim.contact.max_contacts_per_pair: value 9 outside [1, 8]"), std::string::npos)
      << e;
  e = errorOf("sim:\n  box: {size: [0.2, 0.0, 0.2]}\n");
  EXPECT_NE(e.find("sim.yaml:2:15: sim.box.size: every edge must be > 0"), std::string::npos) << e;
  e = errorOf("sim:\n  mismatch: {mass_fraction: 1.0}\n");
  EXPECT_NE(e.find("sim.mismatch.mass_fraction: must be < 1"), std::string::npos) << e;
  e = errorOf("sim:\n  table: {mu: -0.1}\n");
  EXPECT_NE(e.find("sim.table.mu: value -0.1 outside [0, inf]"), std::string::npos) << e;
  e = errorOf("sim:\n  arms:\n    left: {compensates_gravity: maybe}\n");
  EXPECT_NE(e.find("sim.yaml:3:33: sim.arms.left.compensates_gravity: expected true or false"),
            std::string::npos)
      << e;
  e = errorOf("sim:\n  haptic:\n    limits: {max_force: 0}\n");
  EXPECT_NE(e.find("sim.haptic.limits.max_force: must be > 0, got 0"), std::string::npos) << e;
}

// A delay beyond the delay line's length (250 steps of the file's dt) is refused with its key.
TEST(SimConfigFile, TooLongHapticDelayIsNamed) {
  std::string e = errorOf("sim:\n  haptic: {command_delay: 1.0}\n");
  EXPECT_NE(e.find("sim.yaml:2:27: sim.haptic.command_delay: at most 0.25"), std::string::npos)
      << e;
  e = errorOf("sim:\n  dt: 0.002\n  haptic: {feedback_delay: 0.4}\n");
  EXPECT_EQ(e, "");  // 200 steps of 2 ms
  e = errorOf("sim:\n  haptic: {feedback_delay: 0.4}\n");
  EXPECT_NE(e.find("sim.haptic.feedback_delay: at most"), std::string::npos) << e;
}

TEST(SimConfigFile, UnknownKeysAreNamed) {
  std::string e = errorOf("sim:\n  tabel: {}\n");
  EXPECT_NE(e.find("sim.yaml:2:10: sim.tabel: unknown key 'tabel'"), std::string::npos) << e;
  e = errorOf("sim:\n  haptic: {gripper_radius: 0.03}\n");
  EXPECT_NE(e.find("sim.haptic.gripper_radius: unknown key"), std::string::npos) << e;
  e = errorOf("sim: {dt: 0.001}\nsimulation: {}\n");  // nothing beside the sim section
  EXPECT_NE(e.find("sim.yaml:2:13: simulation: unknown key 'simulation'"), std::string::npos) << e;
  e = errorOf("sim:\n  box: [1, 2]\n");
  EXPECT_NE(e.find("sim.yaml:2:8: sim.box: expected a mapping"), std::string::npos) << e;
  e = errorOf("sim:\n  dt: [0.001\n");
  EXPECT_NE(e.find("sim.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("YAML syntax error"), std::string::npos) << e;
}

}  // namespace
}  // namespace bimanual::firmware
