// Interaction controller (eq. 11) on the Panda model: each term against its formula, the relative
// Jacobian against finite differences, both clamps and their counters, bad input, and zero heap
// allocations over 10^4 cycles of controller + estimator + admittance + operator mapping.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "bimanual/control/admittance/admittance.hpp"
#include "bimanual/control/admittance/state_estimator.hpp"
#include "bimanual/control/fic/interaction_controller.hpp"
#include "bimanual/control/math/lie.hpp"
#include "bimanual/control/model/algorithms.hpp"
#include "bimanual/control/operator/operator_interface.hpp"
#include "bimanual/firmware/alloc_probe/alloc_probe.hpp"
#include "error_of.hpp"
#include "panda.hpp"

namespace bimanual::fic {
namespace {

constexpr double kPi = std::numbers::pi;

class InteractionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const urdf::ChainSpec spec = test::pandaSpec();
    sys = urdf::loadBimanual(spec, spec, model::BimanualLayout{});
    q0 << 0.0, -kPi / 4, 0.0, -3 * kPi / 4, 0.0, kPi / 2, kPi / 4;
    hand = sys.left.frameIndex("panda_pad_contact");
    ASSERT_GE(hand, 0);
    in.arm[0].q = in.arm[1].q = q0;
    in.q_d = {q0, q0};
    in.X_W_hand_d = {handPose(0, q0), handPose(1, q0)};
    in.X_L_R_d = lie::relativePose(in.X_W_hand_d[0], in.X_W_hand_d[1]);
    config.dtau_max = 1e9;  // most tests look at one cycle's request
  }
  SE3 handPose(int s, const Vector7& q) {
    const model::ArmModel& arm = s == 0 ? sys.left : sys.right;
    model::ArmData data;
    model::forwardKinematics(arm, data, q);
    return model::framePose(arm, data, hand);
  }
  Matrix6x7 jacobian(int s, const Vector7& q, bool world) {
    const model::ArmModel& arm = s == 0 ? sys.left : sys.right;
    model::ArmData data;
    model::forwardKinematics(arm, data, q);
    Matrix6x7 J;
    if (world)
      model::frameJacobianWorld(arm, data, hand, J);
    else
      model::frameJacobianLocal(arm, data, hand, J);
    return J;
  }

  model::BimanualSystem sys;
  Vector7 q0;
  int hand = -1;
  InteractionInput in;
  InteractionConfig config;
  InteractionController ctrl;
  InteractionOutput out;
};

TEST_F(InteractionTest, InitRejectsAMissingHandFrame) {
  config.hand_frame = "no_such_frame";
  EXPECT_EQ(bimanual::test::errorOf([&] { ctrl.init(sys, config); }),
            "interaction controller: left arm model has no hand frame 'no_such_frame'");
}

TEST_F(InteractionTest, OnTargetAtRestOnlyTheFeedForwardRemains) {
  ctrl.init(sys, config);
  in.lambda_hand_d[0] << 0.1, -0.2, 0.3, 1.0, 2.0, 15.0;
  in.lambda_hand_d[1] << -0.1, 0.2, 0.0, -1.0, 0.5, 15.0;
  ctrl.step(in, out);
  for (int s = 0; s < 2; ++s) {
    // staticTorque: tau_s = G - J_local^T lambda_ext, and lambda_ext = -lambda_hand_d.
    const model::ArmModel& arm = s == 0 ? sys.left : sys.right;
    model::ArmData data;
    Vector7 G, tau_s;
    model::gravity(arm, data, q0, G);
    model::staticTorque(arm, data, q0, hand, Vector6(-in.lambda_hand_d[s]), tau_s);
    EXPECT_LT((out.tau[s] - (tau_s - G)).norm(), 1e-9) << s;
    EXPECT_LT(out.tau_nlpd[s].norm() + out.tau_joint_pd[s].norm() + out.tau_relative[s].norm() +
                  out.tau_coriolis[s].norm(),
              1e-9);
  }
}

TEST_F(InteractionTest, GravityIsAddedOnlyWhenTheBackendDoesNotCompensateIt) {
  config.backend_compensates_gravity = false;
  ctrl.init(sys, config);
  ctrl.step(in, out);
  model::ArmData data;
  Vector7 G;
  model::gravity(sys.left, data, q0, G);
  EXPECT_LT((out.tau[0] - G).norm(), 1e-9);
  config.backend_compensates_gravity = true;
  InteractionController c2;
  c2.init(sys, config);
  InteractionOutput o2;
  c2.step(in, o2);
  EXPECT_LT(o2.tau[0].norm(), 1e-9);
}

TEST_F(InteractionTest, EachTermMatchesItsFormula) {
  ctrl.init(sys, config);
  in.arm[0].dq << 0.1, -0.2, 0.1, 0.2, -0.1, 0.3, 0.2;
  in.q_d[0] = q0 + Vector7::Constant(0.05);
  in.X_W_hand_d[0].p += Vector3(0.01, -0.02, 0.005);
  in.X_W_hand_d[0].R = lie::so3Exp(Vector3(0.0, 0.05, 0.0)) * in.X_W_hand_d[0].R;
  ctrl.step(in, out);
  const FicParams g;
  const SaturatedPd jpd(g.joint);
  for (int j = 0; j < hal::kArmJoints; ++j) {
    EXPECT_NEAR(out.tau_joint_pd[0][j], jpd.force(0.05, in.arm[0].dq[j]), 1e-12);
  }
  // NLPD: first cycle, divergence on E: wrench = E(e) - k_d nu, mapped by J_world^T.
  const Matrix6x7 J = jacobian(0, q0, true);
  const Vector6 e = lie::poseError(in.X_W_hand_d[0], handPose(0, q0));
  const Vector6 nu = J * in.arm[0].dq;
  for (int i = 0; i < 6; ++i) {
    const SaturationParams& p = g.cartesian.dim(i);
    const NlpdShape E(p.f, p.d, g.xi);
    EXPECT_NEAR(out.nlpd_wrench_W[0][i], E.force(e[i]) - p.kd() * nu[i], 1e-9) << i;
  }
  EXPECT_NEAR(e[3], 0.01, 1e-12);
  EXPECT_NEAR(e[1], 0.05, 1e-12);
  EXPECT_LT((out.tau_nlpd[0] - J.transpose() * out.nlpd_wrench_W[0]).norm(), 1e-12);
  // Coriolis: C(q, dq) dq from the model.
  model::ArmData data;
  Vector7 Cdq;
  model::coriolis(sys.left, data, q0, in.arm[0].dq, Cdq);
  EXPECT_LT((out.tau_coriolis[0] - Cdq).norm(), 1e-12);
  // Relative PD: the left hand moves, so the relative twist is nonzero; PD on (error, twist).
  const SaturatedPd6 rpd(g.relative);
  Vector6 nu_rel = lie::relativeTwist(handPose(0, q0), nu, handPose(1, q0), Vector6::Zero());
  EXPECT_LT((out.relative_wrench_L - rpd.force(out.relative_error_L, nu_rel)).norm(), 1e-9);
}

TEST_F(InteractionTest, RelativeJacobianMatchesFiniteDifferences) {
  Vector7 dqL, dqR;
  dqL << 0.3, -0.1, 0.2, 0.4, -0.5, 0.1, 0.2;
  dqR << -0.2, 0.3, 0.1, -0.3, 0.2, 0.4, -0.1;
  Vector7 qL = q0, qR = q0 + Vector7::Constant(0.1);
  Matrix6x14 J_rel;
  relativeJacobian(handPose(0, qL), jacobian(0, qL, true), handPose(1, qR), jacobian(1, qR, true),
                   J_rel);
  const double h = 1e-6;
  const SE3 rel_p = lie::relativePose(handPose(0, qL + h * dqL), handPose(1, qR + h * dqR));
  const SE3 rel_m = lie::relativePose(handPose(0, qL - h * dqL), handPose(1, qR - h * dqR));
  const Vector6 fd = lie::poseError(rel_p, rel_m) / (2 * h);
  Eigen::Matrix<double, 14, 1> dq;
  dq << dqL, dqR;
  EXPECT_LT((J_rel * dq - fd).norm(), 1e-6);
}

TEST_F(InteractionTest, TorqueAndRateClampsHoldAndAreCounted) {
  config.dtau_max = 1000.0;
  config.torque_limit_ratio[0][1] = 0.9;  // the paper's experiment: shoulder at 90 %
  ctrl.init(sys, config);
  in.lambda_hand_d[0] << 50, 50, 50, 500, 500, 500;  // far beyond what the joints can give
  in.lambda_hand_d[1] << -50, 50, -50, 500, -500, 500;
  Vector7 last[2] = {Vector7::Zero(), Vector7::Zero()};
  for (int n = 0; n < 300; ++n) {
    ctrl.step(in, out);
    for (int s = 0; s < 2; ++s) {
      const model::ArmModel& arm = s == 0 ? sys.left : sys.right;
      for (int j = 0; j < hal::kArmJoints; ++j) {
        // The limit bounds what the joint delivers: the command plus the device's gravity.
        EXPECT_NEAR(out.tau_total[s][j], out.tau[s][j] + out.tau_device_gravity[s][j], 1e-12);
        EXPECT_LE(std::abs(out.tau_total[s][j]),
                  arm.tau_max[j] * config.torque_limit_ratio[s][j] + 1e-12);
        EXPECT_LE(std::abs(out.tau[s][j] - last[s][j]), 1.0 + 1e-12);  // 1000 N*m/s * 1 ms
      }
      last[s] = out.tau[s];
    }
  }
  EXPECT_NEAR(std::abs(out.tau_total[0][1]), 0.9 * 87.0, 1e-9);  // reached the reduced limit
  for (int s = 0; s < 2; ++s) {
    const model::ArmModel& arm = s == 0 ? sys.left : sys.right;
    int saturated = 0;
    for (int j = 0; j < hal::kArmJoints; ++j) {
      EXPECT_GT(out.rate_clamp_count[s][j], 0u);  // every joint ramped from 0
      const double total_request = out.tau_request[s][j] + out.tau_device_gravity[s][j];
      const bool over = std::abs(total_request) > arm.tau_max[j] * config.torque_limit_ratio[s][j];
      // A joint whose request is over its limit has been counted on (at least) the cycles since
      // the ramp reached the limit; one that is not over it was never counted.
      if (over) {
        EXPECT_GT(out.torque_clamp_count[s][j], 0u) << s << " " << j;
        ++saturated;
      }
      if (!over && std::abs(total_request) < 0.5 * arm.tau_max[j]) {
        EXPECT_EQ(out.torque_clamp_count[s][j], 0u) << s << " " << j;
      }
    }
    EXPECT_GE(saturated, 3) << s;
  }
  EXPECT_EQ(out.cycles, 300u);
}

TEST_F(InteractionTest, NonFiniteInputRampsTowardsZero) {
  config.dtau_max = 1000.0;
  ctrl.init(sys, config);
  in.lambda_hand_d[0] << 0, 0, 0, 0, 0, 20.0;
  for (int n = 0; n < 50; ++n) ctrl.step(in, out);
  const Vector7 before = out.tau[0];
  in.arm[0].q[3] = std::numeric_limits<double>::quiet_NaN();
  ctrl.step(in, out);
  EXPECT_EQ(out.status, InteractionStatus::kNonFiniteInput);
  EXPECT_TRUE(out.tau[0].allFinite());
  EXPECT_LE((out.tau[0] - before).cwiseAbs().maxCoeff(), 1.0 + 1e-12);
  EXPECT_LE(out.tau[0].norm(), before.norm());
  EXPECT_EQ(out.non_finite_cycles, 1u);
}

TEST_F(InteractionTest, WholeCycleAllocatesNothing) {
  config.dtau_max = 1000.0;
  ctrl.init(sys, config);
  admittance::Admittance adm;
  const SE3 X_W_O{in.X_W_hand_d[0].R, 0.5 * (in.X_W_hand_d[0].p + in.X_W_hand_d[1].p)};
  adm.init(admittance::AdmittanceConfig{}, X_W_O);
  op::OperatorInterface opi;
  std::array<op::DeviceInput, 2> dev;
  op::OperatorConfig ocfg;
  opi.configure(ocfg);
  ASSERT_TRUE(op::ok(opi.reset(in.X_W_hand_d[0], in.X_W_hand_d[1], dev)));
  op::RobotFeedback fb{X_W_O, {in.X_W_hand_d[0], in.X_W_hand_d[1]}};
  op::OperatorTargets targets;
  std::array<op::DeviceForce, 2> forces;
  std::uint64_t count = 0;
  {
    rt::AllocationScope scope;
    for (int n = 0; n < 10000; ++n) {
      const double t = n * 1e-3;
      dev[1].X_base_dev.p = Vector3(0.02 * std::sin(t), 0.01 * std::cos(2 * t), 0.0);
      dev[1].clutch = (n / 1000) % 4 == 3;
      if (n == 3000) opi.setOperationMode(op::OperationMode::kBimanual, adm.target(), dev);
      if (n == 6000) opi.setCommandModes(1, op::CommandMode::kTwist, op::CommandMode::kTwist, dev);
      opi.step(dev, fb, targets, forces);
      Vector6 lambda_ext;
      lambda_ext << 0, 0, 0, 1.0 * std::sin(t), 0, 14.7;
      const admittance::ObjectWrench w =
          admittance::estimateObjectWrench(X_W_O, in.X_W_hand_d[0], lambda_ext, in.X_W_hand_d[1],
                                           lambda_ext, 3.0, Vector3(0, 0, -9.81));
      admittance::AdmittanceInput ain;
      ain.lambda_ext_OW = w.lambda_OW;
      ain.X_W_O_desired = targets.X_W_O;
      ain.X_W_O_adapted = fb.X_W_O_adapted;
      adm.step(ain);
      in.X_W_hand_d = {targets.X_W_L, targets.X_W_R};
      in.arm[0].q = q0 + Vector7::Constant(0.01 * std::sin(3 * t));
      in.arm[0].dq = Vector7::Constant(0.03 * std::cos(3 * t));
      ctrl.step(in, out);
    }
    count = scope.count();
  }
  EXPECT_TRUE(rt::allocationProbeActive());
  EXPECT_EQ(count, 0u);
  EXPECT_EQ(out.cycles, 10000u);
  EXPECT_TRUE(out.tau[0].allFinite() && out.tau[1].allFinite());
}

}  // namespace
}  // namespace bimanual::fic
