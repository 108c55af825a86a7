// Grasp physics: a 3 kg box squeezed between two flat pads (free, force-driven pad bodies, as
// the brief allows) is held still above the friction threshold m*g/(2*mu) and slips below it;
// the measured pad wrenches match the forces applied.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "arm_grasp_util.hpp"
#include "sim_test_util.hpp"

namespace bimanual::sim {
namespace {

struct GraspResult {
  double drift = 0.0;       // m, box CoM displacement over the hold window
  double drop_accel = 0.0;  // m/s^2, downward acceleration estimated over the window
  Vector6 wrench0 = Vector6::Zero(), wrench1 = Vector6::Zero();  // last-step pad wrenches
  int contacts0 = 0, contacts1 = 0;
};

// Each pad: squeeze force F_n along its contact z (into the box), feedforward of its own weight
// and half the box weight, stiff PD on the tangential position and on the orientation.
GraspResult runGrasp(double force_ratio, double settle_s, double hold_s) {
  SimConfig c = test::baseConfig();
  c.pad_mode = PadMode::kFreePads;
  c.table.enabled = false;
  c.floor_enabled = false;
  c.box.mass = 3.0;
  c.box.mu = 0.5;
  c.box.position = Vector3(0.5, -0.3, 0.5);
  auto w = test::makeWorld(c);
  GraspResult r;
  if (!w) return r;
  const double g = 9.81;
  const double Fn = force_ratio * c.box.mass * g / (2.0 * c.box.mu);
  std::array<SE3, 2> X0{w->padContactPose(0), w->padContactPose(1)};
  auto control = [&](int i) {
    const SE3 X = w->padContactPose(i);
    const Vector3 n = X.R.col(2);  // into the box
    const Vector3 v = w->padVelocity(i);
    Vector3 e = X0[static_cast<std::size_t>(i)].p - X.p;
    e -= n * n.dot(e);  // no position control along the normal: the force sets it
    Vector3 vt = v - n * n.dot(v);
    Vector3 f =
        Fn * n + Vector3(0, 0, (w->padMass() + 0.5 * c.box.mass) * g) + 4000.0 * e - 80.0 * vt;
    const Eigen::AngleAxisd aa(X0[static_cast<std::size_t>(i)].R * X.R.transpose());
    Vector3 tq = 20.0 * aa.angle() * aa.axis() - 0.2 * w->padAngularVelocity(i);
    w->addPadWrench(i, f, tq);
  };
  const int settle = static_cast<int>(settle_s / c.dt), hold = static_cast<int>(hold_s / c.dt);
  for (int k = 0; k < settle; ++k) {
    control(0);
    control(1);
    w->step();
  }
  const Vector3 p0 = w->boxComPosition();
  const double v0 = w->boxLinearVelocity().z();
  for (int k = 0; k < hold; ++k) {
    control(0);
    control(1);
    w->step();
    r.drift = std::max(r.drift, (w->boxComPosition() - p0).norm());
  }
  r.drop_accel = -(w->boxLinearVelocity().z() - v0) / (hold * c.dt);
  r.wrench0 = w->padContactWrench(0);
  r.wrench1 = w->padContactWrench(1);
  r.contacts0 = w->padContactCount(0);
  r.contacts1 = w->padContactCount(1);
  EXPECT_TRUE(w->healthy()) << w->fault();
  return r;
}

TEST(SimGrasp, BoxHeldAboveFrictionThreshold) {
  const double ratio = 1.3;  // 30 % above m*g/(2*mu)
  const GraspResult r = runGrasp(ratio, 0.5, 5.0);
  std::printf("squeeze %.2fx m*g/(2mu): box drift over 5 s = %.4f mm, contacts %d/%d\n", ratio,
              r.drift * 1e3, r.contacts0, r.contacts1);
  EXPECT_LT(r.drift, 1e-3);
  EXPECT_EQ(r.contacts0, 4);
  EXPECT_EQ(r.contacts1, 4);

  // Measured wrench at each pad's contact frame = what the box exerts on the pad:
  // normal -F_n along contact z (the box pushes back), friction carrying half the weight
  // (the box pulls the pad down), (almost) no moment for a centred box.
  const double Fn = ratio * 3.0 * 9.81 / (2.0 * 0.5);
  const double half_weight = 0.5 * 3.0 * 9.81;
  for (const Vector6* wr : {&r.wrench0, &r.wrench1}) {
    const Vector3 f = wr->tail<3>();
    EXPECT_NEAR(f.z(), -Fn, 0.01 * Fn) << wr->transpose();
    EXPECT_NEAR(Eigen::Vector2d(f.x(), f.y()).norm(), half_weight, 0.01 * half_weight)
        << wr->transpose();
    // ODE's box-box collider puts the contact points up to half the pad thickness off the face,
    // so friction shows a small moment about the contact origin: |m| <= F_t * 5 mm.
    EXPECT_LT(wr->head<3>().norm(), half_weight * 0.0051) << wr->transpose();
  }
  // Pad 0's contact y axis is W +z, pad 1's is W -z: the box pulls both down.
  EXPECT_NEAR(r.wrench0(4), -half_weight, 0.01 * half_weight);
  EXPECT_NEAR(r.wrench1(4), half_weight, 0.01 * half_weight);
}

TEST(SimGrasp, BoxSlipsBelowFrictionThreshold) {
  const double ratio = 0.6;
  const GraspResult r = runGrasp(ratio, 0.03, 0.15);
  const double theory = 9.81 * (1.0 - ratio);  // g - 2*mu*F_n/m
  std::printf(
      "squeeze %.2fx: box slides, drop acceleration %.3f m/s^2 (theory %.3f), drift %.1f"
      " mm in 0.15 s\n",
      ratio, r.drop_accel, theory, r.drift * 1e3);
  EXPECT_GT(r.drift, 0.05);
  EXPECT_NEAR(r.drop_accel, theory, 0.05 * theory);
}

// The same physics through the arms: both Panda pads squeeze the box (1.5x the minimum normal
// force), lift it 5 cm off the table and hold it; the hand wrench estimates see the squeeze.
void liftAndHold(const SimConfig& c, const char* name) {
  auto w = test::makeWorld(c);
  ASSERT_TRUE(w);
  const double Fn = 1.5 * c.box.mass * 9.81 / (2.0 * c.box.mu);
  test::ArmGraspDriver drv;
  std::string error;
  ASSERT_TRUE(drv.init(*w, Fn, error)) << error;
  ASSERT_TRUE(drv.setLift(0.05, error)) << error;
  drv.enableLift();
  const Vector3 start = w->boxComPosition();
  int k = 0;
  for (; k < 3500; ++k) {  // reach 1.5 s, squeeze, lift at 2.0-3.0 s, settle
    drv.cycle(w->time(), 1.5, 2.0);
    w->step();
    ASSERT_TRUE(w->healthy()) << w->fault();
  }
  const Vector3 held = w->boxComPosition();
  EXPECT_GT(held.z() - start.z(), 0.04) << "box not lifted";
  double drift = 0.0;
  for (; k < 3500 + 5000; ++k) {
    drv.cycle(w->time(), 1.5, 2.0);
    w->step();
    drift = std::max(drift, (w->boxComPosition() - held).norm());
  }
  hal::ArmState s;
  ASSERT_TRUE(drv.arm(0).read(s));
  std::printf(
      "arms, %s: lifted %.1f mm, drift over 5 s %.4f mm, left F_ext_hand force %.2f %.2f %.2f N"
      " (%d contacts)\n",
      name, (held.z() - start.z()) * 1e3, drift * 1e3, s.F_ext_hand(3), s.F_ext_hand(4),
      s.F_ext_hand(5), w->padContactCount(0));
  EXPECT_LT(drift, 1e-3);
  // The box pushes back on the pad (force_z < 0) with at least the commanded squeeze.
  EXPECT_LT(s.F_ext_hand(5), -0.9 * Fn);
  EXPECT_EQ(w->padContactCount(0), 4);
}

TEST(SimGrasp, ArmsLiftAndHoldTheBox) { liftAndHold(test::baseConfig(), "dWorldStep"); }

// The faster iterative stepper with the contact spring it needs holds the box too.
TEST(SimGrasp, ArmsLiftAndHoldTheBoxWithQuickStep) {
  liftAndHold(test::quickStepConfig(), "QuickStep 40");
}

}  // namespace
}  // namespace bimanual::sim
