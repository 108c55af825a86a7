// Our model against orocos KDL (an oracle nobody here wrote) on >= 1000 random in-limit
// configurations: FK of every joint frame and operational frame, world and local Jacobians,
// G, M, C(q,dq) dq and RNEA, for the Panda (identity and rotated+translated base) and for random
// serial 7-DoF URDFs.
#include <gtest/gtest.h>

#include <random>

#include "bimanual/control/model/algorithms.hpp"
#include "bimanual/control/urdf/urdf_loader.hpp"
#include "kdl_oracle.hpp"
#include "panda.hpp"
#include "random_urdf.hpp"

namespace bimanual {
namespace {

using model::ArmData;
using model::ArmModel;
using Vector7 = Eigen::Matrix<double, 7, 1>;
constexpr double kTol = 1e-9;

KDL::JntArray toKdl(const Vector7& v) {
  KDL::JntArray a(7);
  a.data = v;
  return a;
}

double maxAbsDiff(const SE3& a, const SE3& b) {
  return std::max((a.R - b.R).cwiseAbs().maxCoeff(), (a.p - b.p).cwiseAbs().maxCoeff());
}

Vector7 randomIn(std::mt19937& rng, const Vector7& lo, const Vector7& hi) {
  Vector7 v;
  for (int i = 0; i < 7; ++i) v[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
  return v;
}

// Runs every comparison on `configs` random configurations.
// Side branches are lumped with `held` joint positions by both (ours: the loader; KDL: the oracle).
void compareWithKdl(const std::string& xml, const std::string& tip, const SE3& X_W_base,
                    const Vector3& gravity_W, int configs, unsigned seed,
                    const std::string& base = "", const std::vector<urdf::LumpedJoint>& held = {}) {
  urdf::ChainSpec spec;
  spec.base_link = base;
  spec.tip_link = tip;
  spec.X_W_base = X_W_base;
  spec.gravity_W = gravity_W;
  spec.lumped_joints = held;
  const ArmModel m = urdf::loadArmFromString(xml, "test.urdf", spec);
  ArmData d;

  std::map<std::string, double> held_kdl;
  for (const auto& h : held) held_kdl[h.name] = h.position;
  const test::KdlArm kdl = test::kdlArmFromUrdf(xml, m.base_link, tip, X_W_base, held_kdl);
  ASSERT_EQ(kdl.chain.getNrOfJoints(), 7u);
  const KDL::Vector g(gravity_W.x(), gravity_W.y(), gravity_W.z());
  KDL::ChainFkSolverPos_recursive fk(kdl.chain);
  KDL::ChainJntToJacSolver jac(kdl.chain);
  KDL::ChainDynParam dyn(kdl.chain, g);
  KDL::ChainIdSolver_RNE id(kdl.chain, g);

  std::mt19937 rng(seed);
  const Vector7 dq_max = m.dq_max;
  double worst_fk = 0, worst_jac = 0, worst_g = 0, worst_m = 0, worst_c = 0, worst_id = 0;
  for (int n = 0; n < configs; ++n) {
    const Vector7 q = randomIn(rng, m.q_min, m.q_max);
    const Vector7 dq = randomIn(rng, -dq_max, dq_max);
    const Vector7 ddq = randomIn(rng, -10 * Vector7::Ones(), 10 * Vector7::Ones());
    const KDL::JntArray kq = toKdl(q), kdq = toKdl(dq), kddq = toKdl(ddq);

    model::forwardKinematics(m, d, q);
    for (int i = 0; i < 7; ++i) {
      KDL::Frame F;
      ASSERT_GE(fk.JntToCart(kq, F, kdl.segmentCountOfJoint(m.joint_names[i])), 0);
      worst_fk = std::max(worst_fk, maxAbsDiff(d.X_W_joint[i], test::fromKdl(F)));
    }
    for (int f = 0; f < m.num_frames; ++f) {
      const auto [seg, F_seg_frame] = kdl.frameOf(m.frames[f].name);
      KDL::Frame F_seg;
      ASSERT_GE(fk.JntToCart(kq, F_seg, seg), 0);
      const KDL::Frame F = F_seg * F_seg_frame;
      const SE3 X_W_F = model::framePose(m, d, f);
      worst_fk = std::max(worst_fk, maxAbsDiff(X_W_F, test::fromKdl(F)));

      KDL::Jacobian Jk(7);
      ASSERT_GE(jac.JntToJac(kq, Jk, seg), 0);
      Jk.changeRefPoint(F_seg.M * F_seg_frame.p);  // from the segment's tip to the frame
      model::Matrix6N<7> Jw, Jl;
      model::frameJacobianWorld(m, d, f, Jw);
      model::frameJacobianLocal(m, d, f, Jl);
      // KDL: rows [v; omega], reference point at the segment tip, base (= world) axes.
      model::Matrix6N<7> Jw_kdl;
      Jw_kdl.topRows<3>() = Jk.data.bottomRows<3>();
      Jw_kdl.bottomRows<3>() = Jk.data.topRows<3>();
      model::Matrix6N<7> Jl_kdl;
      Jl_kdl.topRows<3>() = X_W_F.R.transpose() * Jw_kdl.topRows<3>();
      Jl_kdl.bottomRows<3>() = X_W_F.R.transpose() * Jw_kdl.bottomRows<3>();
      worst_jac = std::max(worst_jac, (Jw - Jw_kdl).cwiseAbs().maxCoeff());
      worst_jac = std::max(worst_jac, (Jl - Jl_kdl).cwiseAbs().maxCoeff());
    }

    Vector7 G, Cdq, tau;
    model::MatrixNN<7> M;
    model::gravity(m, d, q, G);
    model::coriolis(m, d, q, dq, Cdq);
    model::massMatrix(m, d, q, M);
    model::rnea(m, d, q, dq, ddq, tau);

    KDL::JntArray kG(7), kC(7), ktau(7);
    KDL::JntSpaceInertiaMatrix kM(7);
    ASSERT_GE(dyn.JntToGravity(kq, kG), 0);
    ASSERT_GE(dyn.JntToCoriolis(kq, kdq, kC), 0);
    ASSERT_GE(dyn.JntToMass(kq, kM), 0);
    KDL::Wrenches f_ext(kdl.chain.getNrOfSegments(), KDL::Wrench::Zero());
    ASSERT_GE(id.CartToJnt(kq, kdq, kddq, f_ext, ktau), 0);
    // KDL 1.5's ChainDynParam (built with the gravity vector, as ChainIdSolver_RNE) returns the
    // holding torque, the same sign as our G (tau = M ddq + C dq + G); RNEA at rest must equal it.
    worst_g = std::max(worst_g, (G - kG.data).cwiseAbs().maxCoeff());
    Vector7 tau_rest;
    const Vector7 zero = Vector7::Zero();
    model::rnea(m, d, q, zero, zero, tau_rest);
    worst_g = std::max(worst_g, (tau_rest - G).cwiseAbs().maxCoeff());
    worst_m = std::max(worst_m, (M - kM.data).cwiseAbs().maxCoeff());
    worst_c = std::max(worst_c, (Cdq - kC.data).cwiseAbs().maxCoeff());
    worst_id = std::max(worst_id, (tau - ktau.data).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_fk, kTol);
  EXPECT_LT(worst_jac, kTol);
  EXPECT_LT(worst_g, kTol);
  EXPECT_LT(worst_m, kTol);
  EXPECT_LT(worst_c, kTol);
  EXPECT_LT(worst_id, kTol);
  std::printf("worst |diff| fk %.2e jac %.2e G %.2e M %.2e Cdq %.2e rnea %.2e\n", worst_fk,
              worst_jac, worst_g, worst_m, worst_c, worst_id);
}

SE3 tiltedBase() {
  SE3 X;
  X.R = rotationFromRpy(0.3, -0.7, 1.9);
  X.p = Vector3(0.4, -1.2, 0.75);
  return X;
}

TEST(ModelKdl, PandaWithPadIdentityBase) {
  compareWithKdl(test::pandaXml(), "panda_pad_contact", SE3::Identity(), Vector3(0, 0, -9.81), 1000,
                 1);
}

TEST(ModelKdl, PandaFlangeIdentityBase) {
  compareWithKdl(test::pandaXml(), "panda_link8", SE3::Identity(), Vector3(0, 0, -9.81), 1000, 2);
}

TEST(ModelKdl, PandaRotatedTranslatedBase) {
  compareWithKdl(test::pandaXml(), "panda_pad_contact", tiltedBase(), Vector3(0, 0, -9.81), 1000,
                 3);
}

TEST(ModelKdl, PandaOddGravityDirection) {
  compareWithKdl(test::pandaXml(), "panda_pad_contact", tiltedBase(), Vector3(1.5, -2.0, -9.0),
                 1000, 4);
}

TEST(ModelKdl, RandomSerialArms) {
  for (unsigned seed = 10; seed < 15; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const std::string xml = test::RandomUrdf(seed).make();
    compareWithKdl(xml, "tool", seed % 2 ? tiltedBase() : SE3::Identity(), Vector3(0, 0, -9.81),
                   1000, seed);
  }
}

TEST(ModelKdl, RandomTrees) {
  // Side branches on the chain (fixed, massive and massless, and a gripper held by its joints),
  // and a moving branch on the base's side that the model leaves out.
  const std::vector<urdf::LumpedJoint> held = {{"finger_a", 0.02}, {"wrist_cam", 0.3}};
  for (unsigned seed = 20; seed < 25; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    compareWithKdl(test::RandomUrdf(seed).makeTree(), "tool",
                   seed % 2 ? tiltedBase() : SE3::Identity(), Vector3(0, 0, -9.81), 1000, seed, "",
                   held);
  }
}

// Public descriptions, loaded from the files as shipped (robots/*/SOURCES.md).
TEST(ModelKdl, PandaWithFrankaHandFingersLumped) {
  // Fingers 2 cm open (the second through its mimic), lumped with the hand and the pad.
  compareWithKdl(test::readText(test::sourcePath("robots/panda_hand/panda_hand.urdf")),
                 "panda_pad_contact", tiltedBase(), Vector3(0, 0, -9.81), 1000, 30, "panda_link0",
                 {{"panda_finger_joint1", 0.02}});
}

TEST(ModelKdl, KukaIiwa14WithToolFrames) {
  compareWithKdl(test::readText(test::sourcePath("robots/iiwa14/iiwa14_no_collision.urdf")),
                 "iiwa_link_ee", tiltedBase(), Vector3(0, 0, -9.81), 1000, 31, "base");
}

TEST(ModelKdl, BaxterLeftAndRightArms) {
  const std::string xml = test::readText(test::sourcePath("robots/baxter/baxter.urdf"));
  compareWithKdl(xml, "left_gripper", SE3::Identity(), Vector3(0, 0, -9.81), 1000, 32,
                 "left_arm_mount");
  compareWithKdl(xml, "right_gripper", tiltedBase(), Vector3(0, 0, -9.81), 1000, 33,
                 "right_arm_mount");
}

TEST(ModelKdl, UpstreamFerInertialsAcceptedWithTheWarning) {
  // franka_description's robots/fer/inertials.yaml (tests/data/urdf/SOURCES.md): link 4 violates
  // the triangle inequality; the model takes it as given, and agrees with KDL.
  const std::string xml = test::readText(test::dataPath("urdf/panda_arm_fer_inertials.urdf"));
  urdf::LoadNotes notes;
  (void)urdf::loadArmFromString(xml, "fer.urdf", urdf::ChainSpec{}, &notes);
  ASSERT_EQ(notes.warnings.size(), 1u);
  EXPECT_EQ(
      notes.warnings[0].rfind(
          "fer.urdf: link 'panda_link4' <inertial>: inertia violates the triangle inequality", 0),
      0u)
      << notes.warnings[0];
  compareWithKdl(xml, "panda_link8", tiltedBase(), Vector3(0, 0, -9.81), 1000, 34);
}

TEST(ModelKdl, RandomArmFramesAndMergedInertia) {
  const std::string xml = test::RandomUrdf(7).make();
  const ArmModel loaded = urdf::loadArmFromString(xml, "random.urdf", urdf::ChainSpec{});
  // Default tip is the deepest link; frames are mid (fixed to l3's body), l7 (the last moving
  // link), flange and tool.
  ASSERT_EQ(loaded.num_frames, 4);
  EXPECT_EQ(loaded.frames[0].name, "mid");
  EXPECT_EQ(loaded.frames[0].parent_joint, 2);
  EXPECT_EQ(loaded.frames[1].name, "l7");
  EXPECT_EQ(loaded.frames[2].name, "flange");
  EXPECT_EQ(loaded.frames[3].name, "tool");
  EXPECT_EQ(loaded.base_link, "base");
}

}  // namespace
}  // namespace bimanual
