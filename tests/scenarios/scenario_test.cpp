// The paper's experiments through the whole system: bimanual_fw on the simulated arms, asserted
// from the summary JSON. Box translation and box rotation with and without SEIKO; a stack of
// books moved by a local operator through the admittance, with a wrong object model.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "scenario_runner.hpp"

namespace {

using bimanual::test::json;
using bimanual::test::runRejected;
using bimanual::test::runScenario;
using bimanual::test::runVariant;
using bimanual::test::scenarioHeader;
using bimanual::test::withoutWallClock;

// One shipped scenario run with and without SEIKO, once for all the cases of a suite.
template <const char* kScenario>
class WithAndWithoutSeiko : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    with_ = new json(runScenario(kScenario, ""));
    without_ = new json(runScenario(kScenario, "--no-seiko"));
  }
  static void TearDownTestSuite() {
    delete with_;
    delete without_;
  }
  static inline json* with_ = nullptr;
  static inline json* without_ = nullptr;
};

constexpr char kBoxTranslation[] = "box_translation";
using BoxTranslation = WithAndWithoutSeiko<kBoxTranslation>;

TEST_F(BoxTranslation, WithSeikoTheBoxIsHeldWithoutFaults) {
  const json& s = *with_;
  EXPECT_EQ(s["cycles"], 14000);
  EXPECT_FALSE(s["object_dropped"].get<bool>());
  EXPECT_LT(s["max_object_slip"].get<double>(), 0.005) << "the box slid in the hands";
  EXPECT_TRUE(s["faults"].empty()) << s["faults"];
  EXPECT_EQ(s["final_mode"], "bimanual");
  EXPECT_EQ(s["allocations_after_init"], 0);
  EXPECT_LT(s["max_equilibrium_residual"].get<double>(), 1e-6);
}

TEST_F(BoxTranslation, WithSeikoTheBoxStopsWhereTheShoulderLimitBinds) {
  const json& s = *with_;
  const double target_x = s["final_object_target_position"][0];
  const double adapted_x = s["final_object_adapted_position"][0];
  const double object_x = s["final_object_position"][0];
  const double start_x = s["initial_object_position"][0];
  EXPECT_GT(adapted_x - start_x, 0.2) << "the box followed the operator first";
  EXPECT_GT(target_x - adapted_x, 0.02) << "SEIKO cut the command short of the target";
  EXPECT_LT(std::abs(object_x - adapted_x), 0.01) << "the box is where SEIKO put it";
  // The plan stops 1 % short of the configured limit (torque_margin), for the feedback terms the
  // joints deliver on top of it: the delivered torque keeps the limit within 1 %.
  EXPECT_GT(s["max_shoulder_torque_ratio"].get<double>(), 0.98) << "the limit was reached";
  EXPECT_LE(s["max_configured_torque_ratio"].get<double>(), 1.01);
  EXPECT_LE(s["max_torque_ratio"].get<double>(), 1.0 + 1e-9) << "an actuator limit was exceeded";
}

TEST_F(BoxTranslation, WithoutSeikoTheSameCommandViolatesTheShoulderLimit) {
  const json& s = *without_;
  EXPECT_FALSE(s["seiko_enabled"].get<bool>());
  EXPECT_GT(s["max_shoulder_torque_ratio"].get<double>(),
            (*with_)["max_shoulder_torque_ratio"].get<double>() + 0.02);
  EXPECT_GT(s["max_shoulder_torque_ratio"].get<double>(), 1.03);
}

// Box rotation about W x with the CoM 6 cm above the hands' centre (config/scenarios/
// box_rotation.yaml). On this model the rotation does not stop where the right shoulder binds:
// SEIKO shifts load to the left arm through the contact wrenches and turns the box about z, so the
// adapted rotation falls behind the command and then creeps after it. What is asserted is what
// the paper's claim rests on: the limit is respected with SEIKO, violated without it.
constexpr char kBoxRotation[] = "box_rotation";
using BoxRotation = WithAndWithoutSeiko<kBoxRotation>;

constexpr double kRotationStart = 3.3;  // s, the operator rolls the handle (box_rotation.op)

TEST_F(BoxRotation, WithSeikoTheBoxIsHeldWithoutFaults) {
  const json& s = *with_;
  EXPECT_EQ(s["cycles"], 16000);
  EXPECT_FALSE(s["object_dropped"].get<bool>());
  EXPECT_LT(s["max_object_slip"].get<double>(), 0.005) << "the box slid in the hands";
  EXPECT_TRUE(s["faults"].empty()) << s["faults"];
  EXPECT_EQ(s["final_mode"], "bimanual");
  EXPECT_EQ(s["allocations_after_init"], 0);
  EXPECT_LT(s["max_equilibrium_residual"].get<double>(), 1e-6);
  // The simulated box turned with the adapted pose (it is held, not dropped or twisted loose).
  EXPECT_NEAR(s["final_object_rotation"][0].get<double>(),
              s["final_object_adapted_rotation"][0].get<double>(), 0.03);
}

TEST_F(BoxRotation, WithSeikoTheBoxFollowsUntilTheShoulderBindsThenTheRotationIsAdapted) {
  const json& s = *with_;
  const double bind = s["shoulder_bind_time_s"];
  EXPECT_GT(bind, kRotationStart) << "the shoulder bound before the rotation started";
  // Followed: at the binding, the box had turned with the command and close to it.
  EXPECT_GT(s["adapted_rotation_at_bind"][0].get<double>(), 0.05);
  EXPECT_LT(s["max_adaptation_angle_before_bind"].get<double>(), 0.02);
  // Adapted: after the binding the adapted rotation fell well behind the command.
  EXPECT_GT(s["max_adaptation_angle"].get<double>(), 0.1);
  // The shoulder sits on its configured limit, within 1 % (the margin keeps the plan 1 % short of
  // it for the feedback terms); no joint exceeds its actuator limit.
  EXPECT_GT(s["max_shoulder_torque_ratio"].get<double>(), 0.98);
  EXPECT_LE(s["max_configured_torque_ratio"].get<double>(), 1.01);
  EXPECT_LE(s["max_torque_ratio"].get<double>(), 1.0 + 1e-9);
}

TEST_F(BoxRotation, WithoutSeikoTheShoulderRunsIntoTheActuatorLimitAndTheBoxFalls) {
  const json& s = *without_;
  EXPECT_FALSE(s["seiko_enabled"].get<bool>());
  // The same rotation, unadapted: the right shoulder passes its configured limit up to the
  // actuator's (87 / 65.25 = 1.33 of the configured one).
  EXPECT_GT(s["max_shoulder_torque_ratio"].get<double>(), 1.2);
  EXPECT_LT(s["max_adaptation_angle"].get<double>(), 0.02) << "nothing adapts the command";
  EXPECT_TRUE(s["object_dropped"].get<bool>());
  EXPECT_FALSE(s["faults"].empty());
}

TEST_F(BoxRotation, SameSeedGivesTheSameSummary) {
  json again = runScenario("box_rotation", "");
  json first = *with_;
  EXPECT_EQ(withoutWallClock(first).dump(), withoutWallClock(again).dump());
}

// A stack of three books squeezed between the pads, pushed 10 cm along +x by a local operator
// through the admittance, with the controller's object model 20% off and the arms' models
// perturbed (config/scenarios/stack_push*.yaml). The three files differ only in the admittance
// spring K_d: 200 N/m (shipped trade-off), 20 N/m (admittance end), 2000 N/m (impedance end).
class StackPush : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    balanced_ = new json(runScenario("stack_push", ""));
    admittance_ = new json(runScenario("stack_push_admittance", ""));
    impedance_ = new json(runScenario("stack_push_impedance", ""));
  }
  static void TearDownTestSuite() {
    delete balanced_;
    delete admittance_;
    delete impedance_;
  }
  // How far the stack (its true CoM) moved along the push.
  static double pushFollowed(const json& s) {
    return s["final_object_position"][0].get<double>() -
           s["initial_object_position"][0].get<double>();
  }
  // How far the admittance drove the object target up or down, away from the remote operator's
  // frozen command: the model's 20% mass error read as an external force.
  static double verticalDrift(const json& s) { return s["max_adaptation_offset"][2]; }
  static json* balanced_;
  static json* admittance_;
  static json* impedance_;
};
json* StackPush::balanced_ = nullptr;
json* StackPush::admittance_ = nullptr;
json* StackPush::impedance_ = nullptr;

TEST_F(StackPush, TheConfiguredTorqueLimitsHold) {
  for (const json* s : {balanced_, admittance_, impedance_}) {
    EXPECT_LE((*s)["max_configured_torque_ratio"].get<double>(), 1.01) << (*s)["scenario"];
  }
}

TEST_F(StackPush, NothingFallsAndTheStackFollowsThePush) {
  const json& s = *balanced_;
  EXPECT_EQ(s["cycles"], 10000);
  EXPECT_FALSE(s["object_dropped"].get<bool>());
  EXPECT_LT(s["max_object_slip"].get<double>(), 0.005) << "a book slid in the hands";
  EXPECT_TRUE(s["faults"].empty()) << s["faults"];
  EXPECT_EQ(s["final_mode"], "bimanual");
  EXPECT_EQ(s["allocations_after_init"], 0);
  EXPECT_LE(s["max_torque_ratio"].get<double>(), 1.0 + 1e-9);
  EXPECT_GT(pushFollowed(s), 0.04) << "the local operator's hand moved 10 cm";
  EXPECT_LT(verticalDrift(s), 0.04);
}

TEST_F(StackPush, TheAdmittanceSpringTradesFollowingThePushAgainstDriftFromTheModelError) {
  // Softer spring: the stack follows the push further ...
  EXPECT_GT(pushFollowed(*admittance_), pushFollowed(*balanced_) + 0.02);
  EXPECT_GT(pushFollowed(*balanced_), pushFollowed(*impedance_) + 0.02);
  // ... and the model error drives the target further off.
  EXPECT_GT(verticalDrift(*admittance_), 0.1) << "the admittance end drifts (the paper's claim)";
  EXPECT_GT(verticalDrift(*admittance_), verticalDrift(*balanced_));
  EXPECT_GT(verticalDrift(*balanced_), verticalDrift(*impedance_));
  EXPECT_LT(verticalDrift(*impedance_), 0.01);
  for (const json* s : {admittance_, impedance_}) {
    EXPECT_FALSE((*s)["object_dropped"].get<bool>()) << (*s)["scenario"];
    EXPECT_TRUE((*s)["faults"].empty()) << (*s)["scenario"] << (*s)["faults"];
  }
}

TEST_F(StackPush, SameSeedGivesTheSameSummary) {  // model mismatch is drawn from the seed
  json again = runScenario("stack_push", "");
  json first = *balanced_;
  EXPECT_EQ(withoutWallClock(first).dump(), withoutWallClock(again).dump());
}

TEST(Scenario, BoxTranslationWithTheFrankaHandHoldsTheBox) {
  // robots/panda_hand: a tree (the hand's fingers closed and lumped into link 7), the pad 7 cm
  // further out than on the flange; the experiment's outcome is box_translation's.
  const json s = runScenario("box_translation_hand", "");
  EXPECT_FALSE(s["object_dropped"].get<bool>());
  EXPECT_LT(s["max_object_slip"].get<double>(), 0.005) << "the box slid in the hands";
  EXPECT_TRUE(s["faults"].empty()) << s["faults"];
  EXPECT_EQ(s["final_mode"], "bimanual");
  EXPECT_GT(s["final_object_adapted_position"][0].get<double>() -
                s["initial_object_position"][0].get<double>(),
            0.1)
      << "the box followed the operator";
  EXPECT_LE(s["max_configured_torque_ratio"].get<double>(), 1.01);
  EXPECT_LE(s["max_torque_ratio"].get<double>(), 1.0 + 1e-9);
  EXPECT_EQ(s["allocations_after_init"], 0);
}

TEST(Scenario, SameSeedGivesTheSameSummary) {
  json a = runScenario("box_translation", "--duration 2");
  json b = runScenario("box_translation", "--duration 2");
  EXPECT_EQ(withoutWallClock(a).dump(), withoutWallClock(b).dump());
}

TEST(Scenario, SixtyThousandCyclesWithoutAnAllocation) {
  const json s = runScenario("box_translation", "--duration 60");
  EXPECT_EQ(s["cycles"], 60000);
  EXPECT_EQ(s["allocations_after_init"], 0);
  EXPECT_TRUE(s["faults"].empty()) << s["faults"];
}

// A grasp SEIKO cannot hold is refused when bimanual mode is requested, with the limit it breaks,
// instead of a fault later: the box translation's box with its CoM 9 cm forward of the pads'
// centre needs 1.8 N*m of torsion from each 2 cm pad, at most 0.8 N*m within 100 N. The arms stay
// in teleop, holding their hands; nothing is latched.
TEST(Scenario, AGraspThatCannotBeHeldIsRefusedWithTheReason) {
  const json s = runVariant(
      "box_translation", {{"  com_offset:", "  com_offset: [0.09, 0.0, 0.0]"},
                          {"  contact:", "  contact: {half_x: 0.01, half_y: 0.01, f_max: 100.0}"},
                          {"duration_s:", "duration_s: 1.0"}});
  EXPECT_TRUE(s["faults"].empty()) << s["faults"];
  EXPECT_EQ(s["final_mode"], "teleop");
  ASSERT_EQ(s["refused_grasps"].size(), 1u) << s["events"];
  const std::string why = s["refused_grasps"][0];
  std::printf("      refused: %s\n", why.c_str());
  EXPECT_NE(why.find("pad torsion over by"), std::string::npos) << why;
  EXPECT_EQ(s["allocations_after_init"], 0);
  // The same box centred is taken.
  const json centred = runVariant(
      "box_translation", {{"  contact:", "  contact: {half_x: 0.01, half_y: 0.01, f_max: 100.0}"},
                          {"duration_s:", "duration_s: 1.0"}});
  EXPECT_EQ(centred["final_mode"], "bimanual");
  EXPECT_TRUE(centred["refused_grasps"].empty());
}

// A scenario's own station target, run by bimanual_fw as a user runs it: the box translation
// without its remote operator (the devices rest), an object target 5 cm up and 2 cm forward at
// 0.5 s. The command becomes the target and the simulated box follows it.
TEST(Scenario, AScenariosObjectTargetMovesTheBox) {
  const json s = runVariant(
      "box_translation",
      {{"remote_operator:", "# no remote operator: the devices rest"},
       {"  - {t: 0.020, mode: bimanual}",
        "  - {t: 0.020, mode: bimanual}\n"
        "  - {t: 0.5, object_target: {position: [0.47, -0.30, 0.40], rpy: [1.5707963267948966, "
        "0.0, 0.0]}}"},
       {"duration_s:", "duration_s: 4.0"}});
  const std::vector<double> target = {0.47, -0.30, 0.40};
  const auto distance = [](const json& p, const std::vector<double>& q) {
    return std::hypot(p[0].get<double>() - q[0], p[1].get<double>() - q[1],
                      p[2].get<double>() - q[2]);
  };
  std::printf("      scenario object target: command %.2f mm from it, the box %.2f mm\n",
              1e3 * distance(s["final_object_target_position"], target),
              1e3 * distance(s["final_object_position"], target));
  EXPECT_LT(distance(s["final_object_target_position"], target), 0.001);
  EXPECT_LT(distance(s["final_object_position"], target), 0.005);
  EXPECT_FALSE(s["object_dropped"].get<bool>());
  EXPECT_TRUE(s["faults"].empty()) << s["faults"];
}

TEST(Scenario, BadInputGivesAClearErrorAndNoRun) {
  const std::string text = runRejected("bad", "name: broken\nduration_s: -3\n");
  EXPECT_NE(text.find("duration_s"), std::string::npos) << text;
  EXPECT_NE(text.find("bad.yaml:2"), std::string::npos) << text;
}

TEST(Scenario, AStackedBoxOfTheWrongHeightIsNamed) {
  const std::string text =
      runRejected("bad_stack", scenarioHeader() + "object: {size: [0.2, 0.08, 0.2]}\nstack:\n" +
                                   "  - {size: [0.2, 0.08, 0.2]}\n  - {size: [0.2, 0.08, 0.1]}\n");
  EXPECT_NE(text.find("stack[1]"), std::string::npos) << text;
  EXPECT_NE(text.find("as high as the object"), std::string::npos) << text;
}

TEST(Scenario, APregraspWithoutAnOpenStartIsNamed) {
  const std::string text =
      runRejected("bad_pregrasp", scenarioHeader() + "pregrasp: {opening: 0.04}\n");
  EXPECT_NE(text.find("pregrasp"), std::string::npos) << text;
  EXPECT_NE(text.find("start_grasped: false"), std::string::npos) << text;
}

TEST(Scenario, AFixtureWithAnUnknownKeyIsNamed) {
  const std::string text = runRejected(
      "bad_fixture", scenarioHeader() + "fixtures:\n  - {size: [0.1, 0.1, 0.1], colour: red}\n");
  EXPECT_NE(text.find("fixtures[0]"), std::string::npos) << text;
  EXPECT_NE(text.find("colour"), std::string::npos) << text;
}

}  // namespace
