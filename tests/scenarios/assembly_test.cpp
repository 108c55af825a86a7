// The paper's multi-operator part assembly (config/scenarios/assembly.yaml): the remote operator
// brings the open hands onto part A in independent (teleop) mode, the station switches to
// bimanual mode (the grasp), the remote operator carries A over part B and holds the clutch, and a
// local operator places A on B by hand through the admittance.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "scenario_runner.hpp"

namespace {

using bimanual::test::json;
using bimanual::test::runScenario;
using bimanual::test::withoutWallClock;

double distance(const json& a, const json& b) {
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) sum += std::pow(a[i].get<double>() - b[i].get<double>(), 2);
  return std::sqrt(sum);
}

class Assembly : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { run_ = new json(runScenario("assembly", "")); }
  static void TearDownTestSuite() { delete run_; }
  static inline json* run_ = nullptr;
};

TEST_F(Assembly, TheHandsApproachInTeleopAndGraspInBimanualMode) {
  const json& s = *run_;
  bool teleop = false, grasp = false;
  for (const auto& e : s["events"]) {
    const std::string line = e.get<std::string>();
    teleop = teleop || line.find("idle->teleop") != std::string::npos;
    grasp = grasp || (teleop && line.find("teleop->bimanual") != std::string::npos);
  }
  EXPECT_TRUE(teleop && grasp) << s["events"];
  EXPECT_EQ(s["final_mode"], "bimanual");
  EXPECT_TRUE(s["faults"].empty()) << s["faults"];
  EXPECT_FALSE(s["object_dropped"].get<bool>());
  EXPECT_LT(s["max_object_slip"].get<double>(), 0.005) << "A slid in the hands after the grasp";
}

TEST_F(Assembly, TheLocalOperatorPlacesThePartWithinFiveMillimetres) {
  const json& s = *run_;
  const json& goal = s["goal"];
  ASSERT_TRUE(goal.is_object()) << "the scenario names a goal";
  EXPECT_NEAR(goal["tolerance"].get<double>(), 0.005, 1e-12);
  EXPECT_LE(goal["final_error"].get<double>(), 0.005);
  EXPECT_TRUE(goal["reached"].get<bool>());
  // A travelled from its start to B, and the last stretch was the local operator's: the remote
  // operator's frozen command is well off the mark.
  EXPECT_GT(distance(s["initial_object_position"], goal["position"]), 0.1);
  EXPECT_GT(distance(s["final_object_target_position"], goal["position"]), 0.02);
}

TEST_F(Assembly, LimitsHoldAndTheLoopDoesNotAllocate) {
  const json& s = *run_;
  EXPECT_LE(s["max_torque_ratio"].get<double>(), 1.0 + 1e-9);
  EXPECT_LT(s["max_shoulder_torque_ratio"].get<double>(), 1.0);
  EXPECT_LE(s["max_configured_torque_ratio"].get<double>(), 1.01) << "a configured limit";
  EXPECT_LT(s["max_equilibrium_residual"].get<double>(), 1e-6);
  EXPECT_EQ(s["allocations_after_init"], 0);
  EXPECT_EQ(s["seiko_failures"], 0);
}

TEST_F(Assembly, SameSeedGivesTheSameSummary) {
  EXPECT_EQ(withoutWallClock(*run_).dump(), withoutWallClock(runScenario("assembly", "")).dump());
}

}  // namespace
