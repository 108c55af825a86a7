// Interaction controller of eq. 11; see interaction_controller.hpp for frames and signs.
#include "bimanual/control/fic/interaction_controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "bimanual/control/math/lie.hpp"
#include "bimanual/control/model/algorithms.hpp"

namespace bimanual::fic {

void relativeJacobian(const SE3& X_W_L, const Matrix6x7& J_world_L, const SE3& X_W_R,
                      const Matrix6x7& J_world_R, Matrix6x14& J_rel) {
  // omega = R_L^T (omega_R - omega_L);  v = R_L^T (v_R - v_L + S(p_R - p_L) omega_L).
  const Matrix3 RT = X_W_L.R.transpose();
  const Matrix3 S = skew(X_W_R.p - X_W_L.p);
  J_rel.block<3, hal::kArmJoints>(0, 0) = -RT * J_world_L.topRows<3>();
  J_rel.block<3, hal::kArmJoints>(3, 0) =
      RT * (S * J_world_L.topRows<3>() - J_world_L.bottomRows<3>());
  J_rel.block<3, hal::kArmJoints>(0, hal::kArmJoints) = RT * J_world_R.topRows<3>();
  J_rel.block<3, hal::kArmJoints>(3, hal::kArmJoints) = RT * J_world_R.bottomRows<3>();
}

namespace {
[[noreturn]] void fail(const std::string& what) {
  throw std::runtime_error("interaction controller: " + what);
}
}  // namespace

void InteractionController::init(const model::BimanualSystem& system,
                                 const InteractionConfig& config) {
  try {
    validate(config.gains);
  } catch (const std::runtime_error& e) {
    fail(e.what());
  }
  if (!(config.dt > 0.0)) fail("dt must be > 0");
  if (!(config.dtau_max > 0.0)) fail("dtau_max must be > 0");
  for (int s = 0; s < 2; ++s) {
    const model::ArmModel& arm = s == 0 ? system.left : system.right;
    const char* side = s == 0 ? "left" : "right";
    hand_[s] = arm.frameIndex(config.hand_frame);
    if (hand_[s] < 0) {
      fail(std::string(side) + " arm model has no hand frame '" + config.hand_frame + "'");
    }
    const Vector7& ratio = config.torque_limit_ratio[s];
    if (!((ratio.array() > 0.0).all() && (ratio.array() <= 1.0).all())) {
      fail("torque_limit_ratio must be in (0, 1]");
    }
    if (!(arm.tau_max.array() > 0.0).all()) fail(std::string(side) + " arm model tau_max <= 0");
    tau_limit_[s] = arm.tau_max.cwiseProduct(ratio);
    nlpd_[s] = Nlpd6(config.gains.cartesian, config.gains.xi);
  }
  system_ = &system;
  config_ = config;
  joint_pd_ = SaturatedPd(config.gains.joint);
  relative_pd_ = SaturatedPd6(config.gains.relative);
  tau_last_ = {Vector7::Zero(), Vector7::Zero()};  // FCI: the first command starts from 0
}

void InteractionController::reset(const InteractionInput& in,
                                  const std::array<Vector7, 2>& tau_last) {
  for (int s = 0; s < 2; ++s) {
    const model::ArmModel& arm = s == 0 ? system_->left : system_->right;
    model::ArmData& data = s == 0 ? data_.left : data_.right;
    model::forwardKinematics(arm, data, in.arm[s].q);
    nlpd_[s].reset(lie::poseError(in.X_W_hand_d[s], model::framePose(arm, data, hand_[s])));
  }
  tau_last_ = tau_last;
}

void InteractionController::armTerms(int s, const InteractionInput& in, InteractionOutput& out) {
  const model::ArmModel& arm = s == 0 ? system_->left : system_->right;
  model::ArmData& data = s == 0 ? data_.left : data_.right;
  const ArmState& st = in.arm[s];

  model::coriolis(arm, data, st.q, st.dq, out.tau_coriolis[s]);
  // G is needed either way: added here when the backend does not compensate gravity, and in
  // the torque clamp when it does (the joint then delivers tau + G, and that total is limited).
  model::gravity(arm, data, st.q, out.tau_device_gravity[s]);
  if (config_.backend_compensates_gravity) {
    out.tau_gravity[s].setZero();
  } else {
    out.tau_gravity[s] = out.tau_device_gravity[s];
    out.tau_device_gravity[s].setZero();
  }
  model::forwardKinematics(arm, data, st.q);
  X_W_hand_[s] = model::framePose(arm, data, hand_[s]);
  model::frameJacobianWorld(arm, data, hand_[s], J_world_[s]);
  model::frameJacobianLocal(arm, data, hand_[s], J_local_[s]);

  for (int j = 0; j < hal::kArmJoints; ++j) {
    out.tau_joint_pd[s][j] =
        config_.use_joint_pd ? joint_pd_.force(in.q_d[s][j] - st.q[j], st.dq[j]) : 0.0;
  }
  out.tau_feedforward[s] = config_.use_feedforward
                               ? Vector7(J_local_[s].transpose() * in.lambda_hand_d[s])
                               : Vector7::Zero();
  out.pose_error_W[s] = lie::poseError(in.X_W_hand_d[s], X_W_hand_[s]);
  const Vector6 nu_W = J_world_[s] * st.dq;
  out.nlpd_wrench_W[s] =
      config_.use_nlpd ? nlpd_[s].update(out.pose_error_W[s], nu_W) : Vector6::Zero();
  out.tau_nlpd[s] = J_world_[s].transpose() * out.nlpd_wrench_W[s];
}

void InteractionController::clampAndCount(InteractionOutput& out) {
  const double step_max = config_.dtau_max * config_.dt;
  for (int s = 0; s < 2; ++s) {
    for (int j = 0; j < hal::kArmJoints; ++j) {
      // Limits apply to what the joint delivers: the command plus the gravity the device adds.
      const double g = out.tau_device_gravity[s][j];
      double t = out.tau_request[s][j];
      const double lim = tau_limit_[s][j];
      if (t + g > lim || t + g < -lim) {
        t = std::clamp(t + g, -lim, lim) - g;
        ++out.torque_clamp_count[s][j];
      }
      const double last = tau_last_[s][j];
      if (t > last + step_max || t < last - step_max) {
        t = std::clamp(t, last - step_max, last + step_max);
        ++out.rate_clamp_count[s][j];
      }
      out.tau[s][j] = t;  // within +-lim: last was, and the rate clamp moves towards t
    }
    tau_last_[s] = out.tau[s];
    out.tau_total[s] = out.tau[s] + out.tau_device_gravity[s];
  }
}

void InteractionController::step(const InteractionInput& in, InteractionOutput& out) {
  ++out.cycles;
  for (int s = 0; s < 2; ++s) armTerms(s, in, out);

  const SE3 X_L_R = lie::relativePose(X_W_hand_[0], X_W_hand_[1]);
  relativeJacobian(X_W_hand_[0], J_world_[0], X_W_hand_[1], J_world_[1], J_rel_);
  Eigen::Matrix<double, 2 * hal::kArmJoints, 1> dq;
  dq << in.arm[0].dq, in.arm[1].dq;
  out.relative_error_L = lie::poseError(in.X_L_R_d, X_L_R);
  out.relative_wrench_L = config_.use_relative && in.relative_active
                              ? relative_pd_.force(out.relative_error_L, J_rel_ * dq)
                              : Vector6::Zero();
  const Eigen::Matrix<double, 2 * hal::kArmJoints, 1> tau_rel =
      J_rel_.transpose() * out.relative_wrench_L;
  out.tau_relative[0] = tau_rel.head<hal::kArmJoints>();
  out.tau_relative[1] = tau_rel.tail<hal::kArmJoints>();

  bool finite = true;
  for (int s = 0; s < 2; ++s) {
    out.tau_request[s] = out.tau_coriolis[s] + out.tau_gravity[s] + out.tau_joint_pd[s] +
                         out.tau_feedforward[s] + out.tau_nlpd[s] + out.tau_relative[s];
    finite = finite && out.tau_request[s].allFinite();
  }
  if (!finite) {
    // A NaN/inf input poisons the whole request: ramp both arms towards zero torque instead and
    // re-arm the NLPDs (their state may hold the bad value).
    out.status = InteractionStatus::kNonFiniteInput;
    ++out.non_finite_cycles;
    out.tau_request = {Vector7::Zero(), Vector7::Zero()};
    for (int s = 0; s < 2; ++s) nlpd_[s].reset(Vector6::Zero());
  } else {
    out.status = InteractionStatus::kOk;
  }
  clampAndCount(out);
}

}  // namespace bimanual::fic
