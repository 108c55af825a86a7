// The connector-insertion geometry (config/scenarios/insertion.yaml, as the scenario loader builds
// it in Scenario::sim): a pin under a box (sim::PinConfig) and a socket made of fixtures. The
// hole is real: a pin on its axis, or within the clearance of it, goes to the bottom; a pin held
// 4x the clearance off the axis stops in the mouth; the pin's rounded nose leads a pin dropped
// a few mm off the axis into the hole.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "bimanual/firmware/config/scenario.hpp"
#include "bimanual/firmware/run/sim_backend.hpp"
#include "error_of.hpp"
#include "sim_test_util.hpp"
#include "temp_dir.hpp"

namespace bimanual::sim {
namespace {

struct Insertion {
  firmware::Scenario scenario;
  SimConfig config;
};

Insertion load() {
  Insertion s{firmware::loadScenario(bimanual::test::sourcePath("config/scenarios/insertion.yaml")),
              {}};
  s.config = s.scenario.sim;
  // No arms: the pads are free bodies, built beside the box's start far from the socket, where
  // they fall to the floor; the test then puts the box over the socket.
  s.config.pad_mode = PadMode::kFreePads;
  s.config.box.position = Vector3(2.0, 2.0, 0.5);
  s.config.remote_script.clear();
  return s;
}

// The box's centre when the pin's tip is at `tip` (upright).
Vector3 centreForTip(const Insertion& s, const Vector3& tip) {
  return tip + Vector3(0, 0, s.scenario.object.pin.length + 0.5 * s.scenario.object.size.z());
}
double tipHeight(const Insertion& s, const SimWorld& w) {
  const SE3 X = w.boxPose();
  return (X.p - X.R.col(2) * (s.scenario.object.pin.length + 0.5 * s.scenario.object.size.z())).z();
}

// Steps `seconds`; with `hold`, a stiff spring-damper keeps the box's x, y and orientation where
// they start (a gripper that only lets it move down; stiff, yet stable explicitly at 1 ms for
// this 1 kg box), and gravity pushes it in.
void run(SimWorld& w, double seconds, bool hold) {
  const SE3 X0 = w.boxPose();
  for (int k = 0; k < static_cast<int>(seconds / w.config().dt); ++k) {
    if (hold) {
      const SE3 X = w.boxPose();
      Vector3 f = 2e5 * (X0.p - X.p) - 900.0 * w.boxLinearVelocity();
      f.z() = 0.0;
      const Eigen::AngleAxisd e(X0.R * X.R.transpose());
      const Vector3 tq = 1000.0 * e.angle() * e.axis() - 1.5 * w.boxAngularVelocity();
      w.addBoxWrench(f, tq);
    }
    w.step();
  }
}

// A world with the pin held `offset` along x off the socket's axis, its tip 3 mm above the mouth,
// after 1.5 s of the hold and gravity (nullptr if the world cannot be built).
std::unique_ptr<SimWorld> holdPinOffTheAxis(const Insertion& s, double offset) {
  auto w = test::makeWorld(s.config);
  if (!w) return w;
  const Vector3 bottom = s.scenario.socket.position;
  SE3 X;
  X.p = centreForTip(
      s, Vector3(bottom.x() + offset, bottom.y(), bottom.z() + s.scenario.socket.depth + 0.003));
  w->setBoxPose(X);
  run(*w, 1.5, /*hold=*/true);
  return w;
}

TEST(SimSocket, TheLoaderBuildsTheSocketFromFixtures) {
  const Insertion s = load();
  const firmware::ScenarioSocket& socket = s.scenario.socket;
  ASSERT_TRUE(socket.enabled);
  EXPECT_NEAR(socket.radius - s.scenario.object.pin.radius, 0.0005, 1e-12) << "1 mm diametral";
  // The stand, then the walls and the bottom.
  ASSERT_EQ(s.config.fixtures.size(), 1u + static_cast<std::size_t>(socket.sides) + 1u);
  for (int k = 0; k < socket.sides; ++k) {
    const FixtureConfig& f = s.config.fixtures[static_cast<std::size_t>(1 + k)];
    const Vector3 radial(std::cos(f.yaw), std::sin(f.yaw), 0.0);
    // The wall's inner face is tangent to the hole's circle.
    EXPECT_NEAR(radial.dot(f.position - socket.position) - 0.5 * f.size.x(), socket.radius, 1e-12);
    EXPECT_NEAR(f.position.z() - 0.5 * f.size.z(), socket.position.z(), 1e-12);
    EXPECT_NEAR(f.size.z(), socket.depth, 1e-12);
  }
  const FixtureConfig& bottom = s.config.fixtures.back();
  EXPECT_NEAR(bottom.position.z() + 0.5 * bottom.size.z(), socket.position.z(), 1e-12);
  EXPECT_NEAR(s.config.box.pin.radius, 0.010, 1e-12);
  // The simulation refuses a pin that does not fit its box.
  SimConfig bad = s.config;
  bad.box.pin.radius = 0.06;
  const std::string error = bimanual::test::errorOf([&] { (void)SimWorld::create(bad); });
  EXPECT_NE(error.find("pin"), std::string::npos) << error;
}

// The loader's error for a scenario with these extra lines (a pinned object and a socket).
std::string loadError(const std::string& object_pin, const std::string& socket) {
  const bimanual::test::TempDir dir("socket");
  const std::string path = dir.file("socket.yaml");
  {
    std::ofstream f(path);
    f << "name: t\nduration_s: 1\nsystem: " << bimanual::test::sourcePath("config/bimanual.yaml")
      << "\nobject: {size: [0.1, 0.16, 0.1], table: false, pin: " << object_pin << "}\n"
      << "socket: " << socket << "\n";
  }
  std::string error;
  try {
    firmware::loadScenario(path);
  } catch (const std::exception& e) {
    error = e.what();
  }
  return error;
}

TEST(SimSocket, ABadPinOrSocketIsRefusedWithTheKeyNamed) {
  const std::string pin = "{radius: 0.01, length: 0.05}";
  const std::string socket = "{position: [0.45, -0.3, 0.15], radius: 0.0105}";
  EXPECT_EQ(loadError(pin, socket), "");
  std::string e = loadError(pin, "{position: [0.45, -0.3, 0.15], radius: 0.01}");
  EXPECT_NE(e.find("socket.radius"), std::string::npos) << e;
  EXPECT_NE(e.find("wider than the object's pin"), std::string::npos) << e;
  e = loadError("{radius: 0.06, length: 0.1}", socket);
  EXPECT_NE(e.find("pin.radius"), std::string::npos) << e;
  e = loadError("{radius: 0.01, length: 0.005}", socket);
  EXPECT_NE(e.find("pin.length"), std::string::npos) << e;
  e = loadError(pin, "{position: [0.45, -0.3, 0.15], sides: 16}");
  EXPECT_NE(e.find("socket.sides"), std::string::npos) << e;
  e = loadError(pin, "{position: [0.45, -0.3, 0.15], depth: 0.03, width: 1}");
  EXPECT_NE(e.find("width"), std::string::npos) << e;
}

TEST(SimSocket, APinOnTheAxisOrWithinTheClearanceGoesToTheBottom) {
  const Insertion s = load();
  const Vector3 bottom = s.scenario.socket.position;
  for (const double offset : {0.0, 0.0003}) {
    auto w = holdPinOffTheAxis(s, offset);
    ASSERT_TRUE(w);
    ASSERT_TRUE(w->healthy()) << w->fault();
    EXPECT_NEAR(tipHeight(s, *w), bottom.z(), 5e-4) << "offset " << offset;
    EXPECT_LT(w->boxLinearVelocity().norm(), 1e-3);
  }
}

TEST(SimSocket, APinHeldFourClearancesOffTheAxisStopsInTheMouth) {
  const Insertion s = load();
  const Vector3 bottom = s.scenario.socket.position;
  const double mouth = bottom.z() + s.scenario.socket.depth;
  const double r = s.scenario.object.pin.radius, R = s.scenario.socket.radius;
  ASSERT_GT(R, r);
  const double offset = 4.0 * (R - r);  // 2 mm, towards the flat of the wall at yaw 0
  auto w = holdPinOffTheAxis(s, offset);
  ASSERT_TRUE(w);
  ASSERT_TRUE(w->healthy()) << w->fault();
  // The nose rests on the mouth's edge, its centre above the mouth: the cylinder stays out. (The
  // hold yields 0.4 mm and 7 mrad to the edge's steep push, so the nose sits ~1 mm off the axis
  // and lower than the 2 mm offset alone would put it.)
  EXPECT_GT(tipHeight(s, *w), mouth - r) << "the cylinder entered the hole";
  EXPECT_LT(w->boxLinearVelocity().norm(), 1e-3) << "still moving";
  EXPECT_NEAR(w->boxPose().p.x(), bottom.x() + offset, 5e-4) << "the hold gave way";
}

TEST(SimSocket, TheNoseLeadsAPinDroppedOffTheAxisIntoTheHole) {
  const Insertion s = load();
  const Vector3 bottom = s.scenario.socket.position;
  const double mouth = bottom.z() + s.scenario.socket.depth;
  auto w = test::makeWorld(s.config);
  ASSERT_TRUE(w);
  SE3 X;
  X.p = centreForTip(s, Vector3(bottom.x() + 0.003, bottom.y() - 0.002, mouth + 0.003));
  w->setBoxPose(X);
  run(*w, 2.0, /*hold=*/false);
  ASSERT_TRUE(w->healthy()) << w->fault();
  EXPECT_NEAR(tipHeight(s, *w), bottom.z(), 1e-3);
}

}  // namespace
}  // namespace bimanual::sim
