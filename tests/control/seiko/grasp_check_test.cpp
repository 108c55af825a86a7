// SEIKO's grasp check (grasp_check.hpp): a grasp the hands can hold passes; one they cannot is
// named by the limit that has to give, one test per family of limits, at the box grasp of the
// other SEIKO tests (the arms at the grasp IK's joint angles, q fixed: the check is static).
#include "bimanual/control/seiko/grasp_check.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "seiko_fixture.hpp"

namespace bimanual::seiko {
namespace {

using test::kBoxWidth;
using test::kMidY;
using test::Scene;

class GraspCheck : public ::testing::Test {
 protected:
  // The box at the SEIKO tests' grasp, its CoM `offset_x` (m) along the pads' x (W x) from the
  // centre between them; the hands hold no wrench yet (the check finds one).
  GraspVerdict check(const SeikoConfig& c, double offset_x = 0.0) {
    Seiko s(scene_.left, scene_.right, c);
    hal::JointVector q_L, q_R;
    const Vector3 centre(0.45, kMidY, 0.35);
    firmware::graspConfiguration(scene_.left, scene_.right, "panda_pad_contact", centre, kBoxWidth,
                                 q_L, q_R);
    Vector14 q;
    q << q_L, q_R;
    EXPECT_TRUE(s.setState(q, Vector6::Zero(), Vector6::Zero()).ok());
    EXPECT_TRUE(s.setGraspFromState(Vector3(offset_x, 0.0, 0.5 * kBoxWidth)).ok());
    const GraspVerdict v = s.checkGrasp();
    char text[96];
    describe(v, text, sizeof text);
    std::printf("      %s\n", text);
    text_ = text;
    return v;
  }
  SeikoConfig config(double mass) {
    SeikoConfig c;
    c.object.mass = mass;
    return c;
  }
  Scene scene_;
  std::string text_;
};

TEST_F(GraspCheck, TheShippedBoxGraspIsHoldable) {
  const GraspVerdict v = check(config(3.0));
  EXPECT_TRUE(v.holdable());
  EXPECT_EQ(text_, "holdable");
}

// 3 kg between two pads with mu 0.4 needs 37 N of squeeze per pad; 20 N is allowed.
TEST_F(GraspCheck, FrictionThatCannotCarryTheWeightWithinTheForceLimit) {
  SeikoConfig c = config(3.0);
  c.object.contact.f_max = 20.0;
  const GraspVerdict v = check(c);
  EXPECT_EQ(v.limit, GraspLimit::kFriction);
  // Per pad: half the weight, 14.7 N, against 0.4 x 20 N.
  EXPECT_NEAR(v.excess, 0.5 * 3.0 * 9.81 - 0.4 * 20.0, 0.2);
  EXPECT_NE(text_.find("pad friction over by"), std::string::npos) << text_;
}

// The CoM 10 cm off the pads' centre along x: each pad must twist 1.5 N*m about its normal; 2 cm
// pads at 60 N give at most mu (X + Y) f = 0.96 N*m.
TEST_F(GraspCheck, TorsionOfAnOffCentreObject) {
  SeikoConfig c = config(3.0);
  c.object.contact.f_max = 60.0;
  c.object.contact.half_x = c.object.contact.half_y = 0.02;
  const GraspVerdict v = check(c, 0.10);
  EXPECT_EQ(v.limit, GraspLimit::kTorsion);
  EXPECT_GT(v.excess, 0.1);
  EXPECT_NE(text_.find("pad torsion over by"), std::string::npos) << text_;
  // The same object centred is holdable.
  EXPECT_TRUE(check(c, 0.0).holdable());
}

TEST_F(GraspCheck, AShoulderThatCannotCarryTheLoad) {
  SeikoConfig c = config(3.0);
  c.torque_limit_ratio(1) = c.torque_limit_ratio(8) = 0.05;  // 4.4 N*m
  const GraspVerdict v = check(c);
  EXPECT_EQ(v.limit, GraspLimit::kJointTorque);
  EXPECT_EQ(v.joint, 1);
  EXPECT_NE(text_.find("joint 2 torque over by"), std::string::npos) << text_;
}

// A squeeze of at least 3 kN: no arm delivers it.
TEST_F(GraspCheck, AMinimumNormalForceTheArmsCannotReach) {
  SeikoConfig c = config(3.0);
  c.object.contact.f_min = 3000.0;
  c.object.contact.f_max = 4000.0;
  const GraspVerdict v = check(c);
  EXPECT_FALSE(v.holdable());
  EXPECT_TRUE(v.limit == GraspLimit::kNormalForce || v.limit == GraspLimit::kJointTorque)
      << toString(v.limit);
}

// A centre of pressure outside the pad: both pads in one frame at the object's origin (a
// synthetic problem), which must carry 1 N*m about x with at most 10 N each on 1 cm pads.
TEST(GraspCheckProblem, ACentreOfPressureOutsideThePad) {
  GraspProblem p;
  p.A_lambda << Matrix6::Identity(), Matrix6::Identity();
  p.b << -1.0, 0.0, 0.0, 0.0, 0.0, -20.0;  // A λ + b = 0: τ_x = 1 N*m, f_z = 20 N in total
  for (int h = 0; h < 2; ++h) {
    p.J_local[h].setZero();
    p.tau0[h].setZero();
    p.limit[h].setConstant(100.0);
  }
  p.contact.half_x = p.contact.half_y = 0.01;
  p.contact.f_max = 10.0;
  GraspChecker checker;
  const GraspVerdict v = checker.check(p);
  EXPECT_EQ(v.limit, GraspLimit::kCentreOfPressure);
  EXPECT_NEAR(v.excess, 0.5 - 0.01 * 10.0, 1e-3);  // per pad: 0.5 N*m against Y f_z = 0.1
  // The other pad's centre of pressure gives as much, and both torsion cones (whose rows carry
  // mu tau_x) give too.
  EXPECT_EQ(v.others, 3);
  char text[96];
  describe(v, text, sizeof text);
  EXPECT_STREQ(text, "left pad centre of pressure over by 0.40 N*m (and 3 more)");
  // A squeeze of 100 N per pad (the pads push against each other's reaction: the synthetic
  // object's weight is 200 N along z) moves the centre of pressure back onto the pads: holdable,
  // and the wrenches found satisfy the equilibrium.
  p.b(5) = -200.0;
  p.contact.f_max = 100.0;
  EXPECT_TRUE(checker.check(p).holdable());
  EXPECT_LT((p.A_lambda * checker.lambda() + p.b).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(GraspCheckProblem, TheTextIsBounded) {
  GraspVerdict v;
  v.limit = GraspLimit::kCentreOfPressure;
  v.hand = 1;
  v.excess = 12.345;
  char text[16];
  EXPECT_EQ(describe(v, text, sizeof text), 15u);
  EXPECT_STREQ(text, "right pad centr");
}

// An excess the check finds (above its 1e-4 tolerance) but two decimals would write as 0.00.
TEST(GraspCheckProblem, ATinyExcessIsNotWrittenAsZero) {
  GraspVerdict v;
  v.limit = GraspLimit::kTorsion;
  v.hand = 1;
  v.excess = 0.004;
  char text[96];
  describe(v, text, sizeof text);
  EXPECT_STREQ(text, "right pad torsion over by less than 0.01 N*m");
  v.excess = 0.006;
  describe(v, text, sizeof text);
  EXPECT_STREQ(text, "right pad torsion over by 0.01 N*m");
}

}  // namespace
}  // namespace bimanual::seiko
