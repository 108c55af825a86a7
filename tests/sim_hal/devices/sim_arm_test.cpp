// SimArm, the simulated Panda behind the HAL: an FCI-like arm (the sim adds the model's gravity)
// and a CAN-like one (the controller does) hold still, an uncompensated arm commanded with zero
// torque falls, and read/write are deterministic (sensor noise included) and allocate nothing.
#include <gtest/gtest.h>

#include "bimanual/control/model/algorithms.hpp"
#include "bimanual/firmware/alloc_probe/alloc_probe.hpp"
#include "bimanual/sim_hal/devices/sim_arm.hpp"
#include "bimanual/sim_hal/world/kinematics.hpp"
#include "sim_test_util.hpp"

namespace bimanual::sim {
namespace {

using test::baseConfig;
using test::makeWorld;

Vector3 flangePosition(const SimWorld& w, int arm) {
  const auto& m = w.nominalModel(arm);
  JointFrames X;
  chainForwardKinematics(m, w.armTruth(arm).q, X);
  return chainFramePose(m, X, m.frameIndex("panda_link8")).p;
}

// An FCI-like arm (the sim adds the controller model's G(q)) commanded with tau_d = 0, and a
// CAN-like arm (no compensation) commanded with G(q) computed by the test: both hold still.
TEST(SimArm, ArmCommandedWithModelGravityHoldsStill) {
  SimConfig c = baseConfig();
  c.arms[0].compensates_gravity = true;
  c.arms[1].compensates_gravity = false;
  c.arms[1].q_init << 0.3, -0.4, -0.2, -2.0, 0.4, 1.9, -0.5;
  auto w = makeWorld(c);
  ASSERT_TRUE(w);
  SimArm left(*w, 0), right(*w, 1);
  for (hal::ArmInterface* a :
       {static_cast<hal::ArmInterface*>(&left), static_cast<hal::ArmInterface*>(&right)}) {
    ASSERT_TRUE(a->open());
    ASSERT_TRUE(a->configure());
    ASSERT_TRUE(a->start());
  }
  EXPECT_TRUE(left.compensatesGravity());
  EXPECT_FALSE(right.compensatesGravity());
  const Vector3 f0l = flangePosition(*w, 0), f0r = flangePosition(*w, 1);
  model::ArmData data;
  hal::ArmState sl, sr;
  hal::ArmCommand cl, cr;
  double max_drift_l = 0.0, max_drift_r = 0.0;
  for (int k = 0; k < 10000; ++k) {
    ASSERT_TRUE(left.read(sl));
    ASSERT_TRUE(right.read(sr));
    cl.tau_d.setZero();
    model::gravity(w->nominalModel(1), data, sr.q, cr.tau_d);
    ASSERT_TRUE(left.write(cl));
    ASSERT_TRUE(right.write(cr));
    w->step();
    max_drift_l = std::max(max_drift_l, (flangePosition(*w, 0) - f0l).norm());
    max_drift_r = std::max(max_drift_r, (flangePosition(*w, 1) - f0r).norm());
  }
  RecordProperty("max_flange_drift_left_mm", std::to_string(max_drift_l * 1e3));
  RecordProperty("max_flange_drift_right_mm", std::to_string(max_drift_r * 1e3));
  std::printf("flange drift over 10 s: left (FCI-like) %.4f mm, right (G by test) %.4f mm\n",
              max_drift_l * 1e3, max_drift_r * 1e3);
  EXPECT_LT(max_drift_l, 1e-3);
  EXPECT_LT(max_drift_r, 1e-3);
  EXPECT_EQ(sl.missed_cycles, 0u);
  EXPECT_DOUBLE_EQ(sl.control_command_success_rate, 1.0);
}

TEST(SimArm, ArmCommandedWithZeroTorqueFalls) {
  SimConfig c = baseConfig();
  c.arms[0].compensates_gravity = false;
  auto w = makeWorld(c);
  ASSERT_TRUE(w);
  SimArm arm(*w, 0);
  ASSERT_TRUE(arm.open());
  ASSERT_TRUE(arm.configure());
  ASSERT_TRUE(arm.start());
  const Vector3 f0 = flangePosition(*w, 0);
  hal::ArmCommand cmd;  // zero torque, no gravity compensation anywhere
  for (int k = 0; k < 500; ++k) {
    ASSERT_TRUE(arm.write(cmd));
    w->step();
  }
  const Vector3 f1 = flangePosition(*w, 0);
  std::printf("zero-torque arm: flange moved %.1f mm (z %.1f mm) in 0.5 s\n",
              (f1 - f0).norm() * 1e3, (f1 - f0).z() * 1e3);
  EXPECT_LT(f1.z() - f0.z(), -0.05);
}

TEST(SimArm, StepIsDeterministicAndReportsAllocations) {
  SimConfig c = baseConfig();
  c.arms[0].noise.q = 1e-4;
  c.mismatch.enabled = true;
  auto run = [&](std::uint64_t* allocations) {
    auto w = makeWorld(c);
    SimArm arm(*w, 0);
    EXPECT_TRUE(arm.open() && arm.configure() && arm.start());
    hal::ArmState s;
    hal::ArmCommand cmd;
    cmd.tau_d(1) = 2.0;
    rt::AllocationScope scope;
    for (int k = 0; k < 300; ++k) {
      EXPECT_TRUE(arm.read(s));
      EXPECT_TRUE(arm.write(cmd));
      rt::pauseAllocationCounter();  // the plant: ODE's own memory, reported separately
      w->step();
      rt::resumeAllocationCounter();
    }
    *allocations = scope.count();
    return s.q;
  };
  std::uint64_t a1 = 0, a2 = 0;
  const JointVector q1 = run(&a1), q2 = run(&a2);
  EXPECT_EQ(q1, q2);  // bit-identical
  EXPECT_EQ(a1, 0u) << "SimArm read/write allocated";
}

}  // namespace
}  // namespace bimanual::sim
