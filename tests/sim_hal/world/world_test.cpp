// The ODE world: free fall, fixtures, hand pushes, agreement of the simulated arm dynamics with the
// controller's rigid-body model, model mismatch (the arms behind the HAL: tests/sim_hal/devices).
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "bimanual/control/model/algorithms.hpp"
#include "bimanual/firmware/alloc_probe/alloc_probe.hpp"
#include "bimanual/sim_hal/world/kinematics.hpp"
#include "error_of.hpp"
#include "sim_test_util.hpp"

namespace bimanual::sim {
namespace {

using test::baseConfig;
using test::makeWorld;

TEST(SimWorld, FreeBodyFallsAtG) {
  SimConfig c = baseConfig();
  c.pad_mode = PadMode::kFreePads;
  c.table.enabled = false;
  c.box.position = Vector3(2.0, 2.0, 10.0);  // far from the pads
  auto w = makeWorld(c);
  ASSERT_TRUE(w);
  const Vector3 p0 = w->boxComPosition();
  const int n = 500;
  for (int k = 0; k < n; ++k) w->step();
  const double t = n * c.dt;
  // Semi-implicit Euler: v_n = -g t exactly, z_n = z0 - g h^2 n(n+1)/2.
  EXPECT_NEAR(w->boxLinearVelocity().z(), -9.81 * t, 1e-9);
  EXPECT_NEAR(w->boxComPosition().z() - p0.z(), -9.81 * c.dt * c.dt * n * (n + 1) / 2.0, 1e-9);
  EXPECT_NEAR(w->boxComPosition().x(), p0.x(), 1e-12);
}

// A fixture is a static part: a box dropped on it comes to rest on its top, and a fixture past
// the limit or of a bad size is refused with an error naming it.
TEST(SimWorld, ABoxComesToRestOnAFixture) {
  SimConfig c = baseConfig();
  c.pad_mode = PadMode::kFreePads;
  c.table.enabled = false;
  FixtureConfig f;
  f.size = Vector3(0.3, 0.3, 0.05);
  f.position = Vector3(2.0, 2.0, 0.4);  // top at 0.425, far from the pads
  c.fixtures.push_back(f);
  c.box.size = Vector3(0.1, 0.1, 0.1);
  c.box.position = Vector3(2.0, 2.0, 0.5);  // bottom 2.5 cm above the fixture
  auto w = makeWorld(c);
  ASSERT_TRUE(w);
  for (int k = 0; k < 2000; ++k) w->step();
  EXPECT_NEAR(w->boxPose().p.z(), 0.475, 1e-3);
  EXPECT_LT(w->boxLinearVelocity().norm(), 1e-3);

  c.fixtures.assign(kMaxFixtures + 1, f);
  std::string error = bimanual::test::errorOf([&] { (void)SimWorld::create(c); });
  EXPECT_NE(error.find("fixtures"), std::string::npos) << error;
  c.fixtures.assign(1, f);
  c.fixtures[0].size.x() = 0.0;
  error = bimanual::test::errorOf([&] { (void)SimWorld::create(c); });
  EXPECT_NE(error.find("fixture"), std::string::npos) << error;
}

// A push on the hand (a person's hand on the robot) is felt like contact: in the hand's external
// wrench (hand axes) and, through the plant's Jacobian, in the external joint torques.
TEST(SimWorld, HandPushShowsInTheMeasuredExternalWrenchAndJointTorques) {
  SimConfig c = baseConfig();
  c.box_enabled = false;
  auto w = makeWorld(c);
  ASSERT_TRUE(w);
  const Vector3 f_W(5.0, -3.0, 20.0);
  w->addHandForce(0, f_W);
  w->step();
  const ArmTruth& t = w->armTruth(0);
  const Vector3 f_H = t.X_W_hand.R.transpose() * f_W;
  EXPECT_TRUE(t.F_ext_hand.tail<3>().isApprox(f_H, 1e-12)) << t.F_ext_hand.transpose();
  EXPECT_TRUE(t.F_ext_hand.head<3>().isZero(1e-12));
  model::ArmData data;
  model::forwardKinematics(w->plantModel(0), data, t.q);
  Eigen::Matrix<double, 6, 7> J;
  model::frameJacobianWorld(w->plantModel(0), data, w->handFrame(), J);
  const JointVector tau_expected = J.bottomRows<3>().transpose() * f_W;
  EXPECT_TRUE(t.tau_ext.isApprox(tau_expected, 1e-9)) << t.tau_ext.transpose();
  EXPECT_TRUE(w->armTruth(1).F_ext_hand.isZero());
  // One step only.
  w->step();
  EXPECT_TRUE(w->armTruth(0).F_ext_hand.isZero(1e-12));
  // Non-finite pushes are ignored.
  w->addHandForce(0, Vector3(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0));
  w->step();
  EXPECT_TRUE(w->healthy());
}

// ODE enforces joint constraints at the velocity level and feeds position errors back with ERP
// (0.2 per step): in the first step after a teleport the centripetal part of C(q,dq)dq is
// missing, and it is supplied by the ERP feedback after a geometric transient ((1-ERP)^k).
// So each trial teleports the arm, steps 40 times under constant torque ((0.8)^40 ~ 1e-4 of the
// transient left), then compares one step's finite-difference acceleration with the model at
// that step's start state. Remaining differences: ODE's explicit gyroscopic terms and the
// first-order integration, O(h) relative: the assertion allows 1 % of |ddq| + 0.05 rad/s^2.
TEST(SimWorld, DynamicsAgreeWithControllerModel) {
  SimConfig c = baseConfig();
  c.box_enabled = false;
  c.table.enabled = false;
  c.floor_enabled = false;
  auto w = makeWorld(c);
  ASSERT_TRUE(w);
  const model::ArmModel& nominal = w->nominalModel(0);
  const model::ArmModel& plant = w->plantModel(0);
  model::ArmData data;
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst_margin = 0.0, worst_rel = 0.0, worst_diag_rel = 0.0, worst_first_rel = 0.0;
  const int trials = 100;
  for (int trial = 0; trial < trials; ++trial) {
    JointVector q, dq, tau;
    for (int j = 0; j < 7; ++j) {
      const double mid = 0.5 * (nominal.q_min(j) + nominal.q_max(j));
      const double half = 0.5 * (nominal.q_max(j) - nominal.q_min(j)) - 0.3;
      q(j) = mid + half * u(rng);
      dq(j) = 1.0 * u(rng);
    }
    JointVector G0;
    model::gravity(plant, data, q, G0);
    for (int j = 0; j < 7; ++j) tau(j) = G0(j) + 0.05 * nominal.tau_max(j) * u(rng);
    w->setArmConfiguration(0, q, dq);
    w->setArmTorque(0, tau);
    auto predict = [&](const JointVector& qq, const JointVector& vv) {
      Eigen::Matrix<double, 7, 7> M;
      JointVector Cdq, G;
      model::massMatrix(plant, data, qq, M);
      M.diagonal() += c.plant.armature;  // the plant's armature: M + diag(a)
      model::coriolis(plant, data, qq, vv, Cdq);
      model::gravity(plant, data, qq, G);
      return JointVector(M.ldlt().solve(tau - Cdq - G));
    };
    {
      w->step();  // first step after teleport: report the missing-centripetal transient
      const JointVector a = (w->armTruth(0).dq - dq) / c.dt, p = predict(q, dq);
      worst_first_rel = std::max(worst_first_rel, (a - p).norm() / std::max(1.0, p.norm()));
    }
    for (int k = 0; k < 39; ++k) w->step();
    const JointVector q0 = w->armTruth(0).q, dq0 = w->armTruth(0).dq;
    w->step();
    const JointVector ddq_sim = (w->armTruth(0).dq - dq0) / c.dt;
    const JointVector ddq_model = predict(q0, dq0);
    // Without the armature the model would be far off (reported, not asserted).
    Eigen::Matrix<double, 7, 7> Mn;
    JointVector Cn, Gn;
    model::massMatrix(nominal, data, q0, Mn);
    model::coriolis(nominal, data, q0, dq0, Cn);
    model::gravity(nominal, data, q0, Gn);
    const JointVector ddq_diag = Mn.ldlt().solve(tau - Cn - Gn);

    const double err = (ddq_sim - ddq_model).norm();
    worst_margin = std::max(worst_margin, err / (0.01 * ddq_model.norm() + 0.05));
    worst_rel = std::max(worst_rel, err / std::max(1.0, ddq_model.norm()));
    worst_diag_rel =
        std::max(worst_diag_rel, (ddq_sim - ddq_diag).norm() / std::max(1.0, ddq_diag.norm()));
  }
  std::printf(
      "ddq sim vs M+diag(armature) model: worst relative error %.2e (%.2f of the"
      " tolerance); first step after teleport %.2e; vs M without armature: %.2e\n",
      worst_rel, worst_margin, worst_first_rel, worst_diag_rel);
  EXPECT_LT(worst_margin, 1.0);
}

// The largest joint acceleration of arm 0 released at rest at 20 random configurations under the
// controller model's gravity torque G(q): zero when the simulated bodies carry the model's masses
// and centres of mass.
double worstRestingAcceleration(SimWorld& w, const SimConfig& c) {
  const model::ArmModel& m = w.nominalModel(0);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    JointVector q;
    for (int j = 0; j < 7; ++j) {
      q(j) = 0.5 * (m.q_min(j) + m.q_max(j)) + (0.5 * (m.q_max(j) - m.q_min(j)) - 0.3) * u(rng);
    }
    JointVector G;
    model::ArmData data;
    model::gravity(m, data, q, G);
    w.setArmConfiguration(0, q, JointVector::Zero());
    w.setArmTorque(0, G);
    w.step();
    worst = std::max(worst, w.armTruth(0).dq.cwiseAbs().maxCoeff() / c.dt);
  }
  return worst;
}

SimConfig armOnly(const std::string& urdf, const std::string& hand_frame) {
  SimConfig c = baseConfig();
  c.urdf_path = bimanual::test::sourcePath(urdf);
  c.hand_frame = hand_frame;
  c.box_enabled = false;
  c.table.enabled = false;
  c.floor_enabled = false;
  return c;
}

TEST(SimWorld, ThePandaWithItsHandIsSimulatedFromTheSameTree) {
  // Fingers closed and lumped into link 7 as in the model: mass and gravity torques agree.
  SimConfig c = armOnly("robots/panda_hand/panda_hand.urdf", "panda_pad_contact");
  c.lumped_joints = {{"panda_finger_joint1", 0.0}};
  auto w = makeWorld(c);
  ASSERT_TRUE(w);
  EXPECT_NEAR(w->nominalModel(0).body[6].mass, 0.735522 + 0.6544 + 2 * 0.0291 + 0.20, 1e-12);
  // It says what of the description it does not simulate.
  ASSERT_EQ(w->notes().size(), 1u);
  EXPECT_NE(w->notes()[0].find("the URDF's <collision> geometry on them (10 elements, 1 mesh) is "
                               "not used"),
            std::string::npos)
      << w->notes()[0];
  const double a = worstRestingAcceleration(*w, c);
  std::printf("panda_hand released at rest under the model's G: worst |ddq| %.2e rad/s^2\n", a);
  EXPECT_LT(a, 1e-3);
}

TEST(SimWorld, AnInconsistentArmInertiaIsRefusedUnlessTheNearestConsistentIsAskedFor) {
  // franka_description's FER inertials: link 4 violates the triangle inequality.
  SimConfig c = armOnly("tests/data/urdf/panda_arm_fer_inertials.urdf", "panda_link8");
  std::string error;
  try {
    (void)SimWorld::create(c);
  } catch (const std::runtime_error& e) {
    error = e.what();
  }
  EXPECT_NE(error.find("sim: the body moved by panda_joint4 in " + c.urdf_path +
                       " has an inertia that violates the triangle inequality"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("set arm_inertia: nearest_consistent in sim.yaml"), std::string::npos);
  c.nearest_consistent_inertia = true;
  auto w = makeWorld(c);
  ASSERT_TRUE(w);
  // The nearest consistent inertia keeps mass and centre of mass: gravity is the model's.
  const double a = worstRestingAcceleration(*w, c);
  std::printf(
      "FER inertials (nearest consistent) at rest under the model's G: worst |ddq| "
      "%.2e rad/s^2\n",
      a);
  EXPECT_LT(a, 1e-3);
}

TEST(SimWorld, MismatchPerturbsPlantNotNominal) {
  SimConfig c = baseConfig();
  c.mismatch.enabled = true;
  auto w = makeWorld(c);
  ASSERT_TRUE(w);
  double max_ratio_dev = 0.0;
  for (int j = 0; j < 7; ++j) {
    const double r = w->plantModel(0).body[static_cast<std::size_t>(j)].mass /
                     w->nominalModel(0).body[static_cast<std::size_t>(j)].mass;
    EXPECT_LE(std::abs(r - 1.0), 0.2 + 1e-12);
    max_ratio_dev = std::max(max_ratio_dev, std::abs(r - 1.0));
  }
  EXPECT_GT(max_ratio_dev, 0.01);
}

}  // namespace
}  // namespace bimanual::sim
