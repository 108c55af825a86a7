// Issue 8, scenario 5 (config/scenarios/insertion.yaml): a connector held by both hands, its pin
// inserted by teleoperation into a socket with 1 mm (diametral) clearance. It must reach full
// depth without exceeding the torque or the contact limits, and the pin must really be in the hole.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>

#include "scenario_runner.hpp"

namespace {

using bimanual::test::json;
using bimanual::test::runScenario;
using bimanual::test::withoutWallClock;

// The scenario's geometry (insertion.yaml): housing height, pin length, socket.
constexpr double kHousingHalfHeight = 0.05;  // m
constexpr double kPinLength = 0.05;          // m, housing bottom to tip
constexpr double kRadialClearance = 0.0005;  // m: hole radius 10.5 mm, pin radius 10 mm
using Vec = std::array<double, 3>;
constexpr Vec kSocketBottom{0.45, -0.30, 0.15};  // m, W

Vec vec(const json& a) { return {a[0].get<double>(), a[1].get<double>(), a[2].get<double>()}; }
double norm(const Vec& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

// The pin's tip, W, from the housing's final centre and its rotation (vector) since the start,
// when it stood upright: the tip lies on the housing's z axis, below its centre. The rotated z
// axis is Rodrigues' R e_z = e_z cos a + (k x e_z) sin a + k k_z (1 - cos a).
Vec pinTip(const json& s) {
  const Vec rv = vec(s["final_object_rotation"]);
  const double a = norm(rv);
  Vec z{0.0, 0.0, 1.0};
  if (a > 0.0) {
    const Vec k{rv[0] / a, rv[1] / a, rv[2] / a};
    const double c = std::cos(a), sn = std::sin(a);
    z = {k[1] * sn + k[0] * k[2] * (1 - c), -k[0] * sn + k[1] * k[2] * (1 - c),
         c + k[2] * k[2] * (1 - c)};
  }
  const Vec p = vec(s["final_object_position"]);
  const double l = kHousingHalfHeight + kPinLength;
  return {p[0] - l * z[0], p[1] - l * z[1], p[2] - l * z[2]};
}

std::string str(const Vec& v) {
  return std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]);
}

class Insertion : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    with_ = new json(runScenario("insertion", ""));
    without_ = new json(runScenario("insertion", "--no-seiko"));
  }
  static void TearDownTestSuite() {
    delete with_;
    delete without_;
  }
  static inline json* with_ = nullptr;
  static inline json* without_ = nullptr;
};

void expectFullDepthInTheHole(const json& s) {
  EXPECT_TRUE(s["faults"].empty()) << s["faults"];
  EXPECT_FALSE(s["object_dropped"].get<bool>());
  EXPECT_EQ(s["final_mode"], "bimanual");
  const Vec tip = pinTip(s);
  // Full depth: the tip on the bottom (a contact's penetration is a fraction of a millimetre).
  EXPECT_NEAR(tip[2], kSocketBottom[2], 0.001) << "tip " << str(tip);
  // In the hole: on its axis within the radial clearance (and ODE's contact softness).
  EXPECT_LE(std::hypot(tip[0] - kSocketBottom[0], tip[1] - kSocketBottom[1]),
            kRadialClearance + 2e-4)
      << "tip " << str(tip);
  // And upright: 30 mm deep with 0.5 mm of play leaves about 2 degrees.
  EXPECT_LT(norm(vec(s["final_object_rotation"])), 0.035);
  const json& goal = s["goal"];
  ASSERT_TRUE(goal.is_object()) << "the scenario names the full-depth pose as its goal";
  EXPECT_TRUE(goal["reached"].get<bool>()) << goal;
  // It came from the stand, 6 cm behind and 4 cm above.
  const Vec from = vec(s["initial_object_position"]), to = vec(goal["position"]);
  EXPECT_GT(norm({from[0] - to[0], from[1] - to[1], from[2] - to[2]}), 0.06);
}

TEST_F(Insertion, ThePinReachesFullDepthInTheHole) { expectFullDepthInTheHole(*with_); }

TEST_F(Insertion, TorqueAndContactLimitsHold) {
  const json& s = *with_;
  EXPECT_LE(s["max_torque_ratio"].get<double>(), 1.0 + 1e-9);
  EXPECT_LT(s["max_shoulder_torque_ratio"].get<double>(), 1.0);
  EXPECT_LE(s["max_configured_torque_ratio"].get<double>(), 1.01) << "a configured limit";
  EXPECT_NEAR(s["pad_normal_force_limit"].get<double>(), 80.0, 1e-9);
  EXPECT_GT(s["max_pad_normal_force"].get<double>(), 5.0) << "the pads squeeze the housing";
  EXPECT_LE(s["max_pad_normal_force"].get<double>(), s["pad_normal_force_limit"].get<double>());
  EXPECT_LT(s["max_object_slip"].get<double>(), 0.001) << "the housing slid in the hands";
  EXPECT_LT(s["max_equilibrium_residual"].get<double>(), 1e-6);
  EXPECT_EQ(s["allocations_after_init"], 0);
  EXPECT_EQ(s["seiko_failures"], 0);
  EXPECT_EQ(s["torque_clamps"], 0);
}

// The insertion itself is the hands' impedance yielding to the socket, so it succeeds without
// SEIKO too (the paper's with/without contrast is scenarios 1 and 2). Without SEIKO's planned
// contact forces the pads squeeze harder (measured 42 N against SEIKO's 12 N) and the housing
// moves more in the hands (0.3 mm against 0.01 mm).
TEST_F(Insertion, WithoutSeikoThePinGoesInTooWithAHarderSqueeze) {
  const json& s = *without_;
  EXPECT_FALSE(s["seiko_enabled"].get<bool>());
  expectFullDepthInTheHole(s);
  EXPECT_LE(s["max_torque_ratio"].get<double>(), 1.0 + 1e-9);
  EXPECT_GT(s["max_pad_normal_force"].get<double>(),
            (*with_)["max_pad_normal_force"].get<double>());
  EXPECT_EQ(s["allocations_after_init"], 0);
}

TEST_F(Insertion, SameSeedGivesTheSameSummary) {
  EXPECT_EQ(withoutWallClock(*with_).dump(), withoutWallClock(runScenario("insertion", "")).dump());
}

}  // namespace
