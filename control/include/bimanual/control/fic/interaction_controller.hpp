// The interaction controller of the paper (eq. 11), for the two arms together:
//
//   tau = C(q,dq) dq + [G(q) iff the backend does not compensate gravity]
//       + PD_joint(q_d, q, dq)                         joint-space saturated PD (eq. 12)
//       + J_local^T lambda_d                           SEIKO's contact wrenches, feed-forward
//       + J_world^T NLPD(X_d, X, nu)                   per-hand Cartesian NLPD (eq. 13)
//       + J_rel^T PD_rel(X_rel_d, X_rel, nu_rel)       relative-pose saturated PD (bimanual only)
//
// then clamped to the joint torque limits and rate-limited (the FCI rejects |dtau/dt| above
// 1000 N*m/s), both clamps counted per joint.
//
// Frames and signs:
//  - Hand frame H (panda_pad_contact). X_d, X: hand poses in W. NLPD error per dimension
//    e = [log(R_d R^T); p_d - p] (W axes); the rate is nu = J_world dq = [omega_W; v_W], so the
//    NLPD wrench [torque; force] acts at the hand origin in W axes and tau = J_world^T wrench.
//  - lambda_d is the wrench the hand applies ON THE OBJECT, [torque; force] in H; the joint
//    torque that produces it is +J_local^T lambda_d.
//  - Relative pose X_rel = X_L_R (right hand in the left hand frame). Error in L axes,
//    e_rel = [log(R_LR_d R_LR^T); p_LR_d - p_LR]; nu_rel = J_rel dq is the twist of R relative to
//    L, in L axes at R's origin: J_rel = blockdiag(R_W_L^T, R_W_L^T) *
//      [[-Jw_L,                      Jw_R],
//       [-Jv_L + S(p_R - p_L) Jw_L,  Jv_R]]
//    so tau = J_rel^T wrench_rel pushes the hands towards the desired relative pose with equal
//    and opposite wrenches (no net wrench on a held object).
// Allocation-free after construction.
#pragma once

#include <array>
#include <cstdint>

#include "bimanual/control/fic/fic_params.hpp"
#include "bimanual/control/fic/nlpd.hpp"
#include "bimanual/control/fic/saturated_pd.hpp"
#include "bimanual/control/model/algorithms.hpp"

namespace bimanual::fic {

inline constexpr int kArmJoints = model::kArmDof;
using Vector7 = Eigen::Matrix<double, kArmJoints, 1>;

struct InteractionLimits {
  std::array<Vector7, 2> tau_max;  // N*m, per arm (the joint limits times any configured ratio)
  double dtau_max = 1000.0;        // N*m/s
  double period = 1e-3;            // s
};

struct InteractionInputs {
  std::array<Vector7, 2> q, dq;          // measured
  std::array<Vector7, 2> q_d;            // SEIKO's desired joints
  std::array<SE3, 2> X_W_H_d;            // desired hand poses (SEIKO's FK)
  std::array<Vector6, 2> lambda_d;       // desired contact wrenches (hand on object, hand frame)
  SE3 X_L_R_d;                           // desired relative pose (the grasp)
  bool relative = false;                 // relative PD on (bimanual mode)
  std::array<bool, 2> add_gravity{false, false};  // backend does not compensate gravity
};

struct InteractionOutputs {
  std::array<Vector7, 2> tau;                 // to send
  std::array<Vector7, 2> tau_feedforward;     // C dq + G (if added) + J^T lambda_d
  std::array<Vector6, 2> wrench_nlpd_W;       // NLPD wrench at each hand, W axes
  Vector6 wrench_rel_L = Vector6::Zero();     // relative PD wrench, L axes
  std::array<SE3, 2> X_W_H;                   // measured hand poses
  std::array<Vector6, 2> twist_W;             // measured hand twists [omega; v], W axes
  std::array<std::uint8_t, 2> torque_clamp_mask{}, rate_clamp_mask{};
  std::uint64_t torque_clamps = 0, rate_clamps = 0;  // cumulative counts of clamped joints
};

class InteractionController {
 public:
  // Init-time; both models must carry `hand_frame` (initError() says otherwise).
  InteractionController(const model::ArmModel& left, const model::ArmModel& right,
                        const FicParams& params, const InteractionLimits& limits,
                        const char* hand_frame = "panda_pad_contact");
  const char* initError() const { return init_error_; }

  // Restarts the NLPDs from the current errors and the rate limiter from `tau_now` (the torque
  // the arms currently receive), so that a mode change or a reset causes no jump.
  void reset(const InteractionInputs& in, const std::array<Vector7, 2>& tau_now);
  void setLimits(const InteractionLimits& limits) { limits_ = limits; }
  const InteractionLimits& limits() const { return limits_; }

  void compute(const InteractionInputs& in, InteractionOutputs& out) noexcept;

 private:
  void kinematics(const InteractionInputs& in, InteractionOutputs& out);
  Vector6 handError(int arm, const InteractionInputs& in, const InteractionOutputs& out) const;
  void relativeTerms(const InteractionInputs& in, InteractionOutputs& out,
                     std::array<Vector7, 2>& tau);
  void clamp(InteractionOutputs& out);

  const model::ArmModel* model_[2];
  model::ArmData data_[2];
  int hand_[2] = {-1, -1};
  const char* init_error_ = nullptr;
  FicParams params_;
  InteractionLimits limits_;
  SaturatedPd joint_pd_;
  Nlpd6 nlpd_[2];
  SaturatedPd6 relative_pd_;
  std::array<Eigen::Matrix<double, 6, kArmJoints>, 2> J_world_, J_local_;
  std::array<Vector7, 2> tau_prev_;
  bool have_prev_ = false;
};

}  // namespace bimanual::fic
