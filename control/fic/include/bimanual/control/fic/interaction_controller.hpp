// The interaction controller of eq. 11 for the two arms holding one object:
//   tau = C(q,dq) dq + [G(q) unless the backend compensates gravity] + PD_joint(q_d, q, dq)
//       + J_local^T lambda_d + J_world^T NLPD(X_d, X, nu) + J_rel^T PD_rel(X_L_R_d, X_L_R, nu_rel)
// then clamped so that the torque each joint delivers (the command plus the gravity a compensating
// backend adds itself) stays within its limit (tau_max times a per-joint ratio) and rate-limited to
// |d tau / dt| <= dtau_max (FCI: 1000 N*m/s), with both clamps counted per joint.
//
// Frames and signs:
//  - hand frame of each arm = operational frame "panda_pad_contact" (z into the object);
//  - X_d, X: hand poses in W; the NLPD error is lie::poseError(X_d, X) in W's axes and its wrench
//    [torque; force] acts at the hand origin with W's axes, mapped by J_world (world-aligned);
//  - lambda_d: the wrench the hand applies ON the object (SEIKO's), [torque; force] in the hand
//    frame. The model's lambda is the external wrench on the robot (algorithms.hpp), i.e.
//    -lambda_d, so the arm must supply tau_ff = +J_local^T lambda_d;
//  - relative pose X_L_R = X_W_L^-1 X_W_R (R's hand in L's hand frame). Its error
//    poseError(X_L_R_d, X_L_R) and the relative twist nu_rel = J_rel [dq_L; dq_R] are in L's axes
//    (lie::relativeTwist). The wrench w_rel = PD_rel(...) is the generalised force on the relative
//    pose; J_rel^T w_rel distributes it to both arms (power w_rel . nu_rel = tau . dq).
// init() is init-time and throws; after it nothing allocates, and reset() and step() never throw.
#pragma once

#include <array>
#include <cstdint>

#include "bimanual/control/fic/fic_params.hpp"
#include "bimanual/control/fic/nlpd.hpp"
#include "bimanual/control/fic/saturated_pd.hpp"
#include "bimanual/control/model/bimanual_system.hpp"

namespace bimanual::fic {

using Vector7 = hal::JointVector;
using Matrix6x7 = Eigen::Matrix<double, 6, hal::kArmJoints>;
using Matrix6x14 = Eigen::Matrix<double, 6, 2 * hal::kArmJoints>;

// J_rel such that lie::relativeTwist(X_W_L, J_L dq_L, X_W_R, J_R dq_R) = J_rel [dq_L; dq_R]
// (twist of R's hand relative to L's hand, in L's axes), from the world-aligned Jacobians.
void relativeJacobian(const SE3& X_W_L, const Matrix6x7& J_world_L, const SE3& X_W_R,
                      const Matrix6x7& J_world_R, Matrix6x14& J_rel);

struct ArmState {
  Vector7 q = Vector7::Zero();   // rad, measured
  Vector7 dq = Vector7::Zero();  // rad/s, measured
};

// Index 0 = left arm (L), 1 = right arm (R).
struct InteractionInput {
  std::array<ArmState, 2> arm;
  std::array<Vector7, 2> q_d{Vector7::Zero(), Vector7::Zero()};            // SEIKO's desired joints
  std::array<SE3, 2> X_W_hand_d;                                           // desired hand poses
  std::array<Vector6, 2> lambda_hand_d{Vector6::Zero(), Vector6::Zero()};  // hand on object
  SE3 X_L_R_d;  // desired pose of R's hand in L's hand frame
  // The relative PD couples the hands; it belongs to a held object. Off, each hand answers a push
  // on its own (independent teleoperation); the torque-rate limit smooths the switch.
  bool relative_active = true;
};

struct InteractionConfig {
  FicParams gains;
  bool backend_compensates_gravity = true;  // libfranka adds g(q) itself
  std::array<Vector7, 2> torque_limit_ratio{Vector7::Ones(), Vector7::Ones()};  // of tau_max
  double dtau_max = 1000.0;                                                     // N*m/s (FCI)
  double dt = 1e-3;                                                             // s
  const char* hand_frame = "panda_pad_contact";
  // Terms can be switched off for tests and commissioning.
  bool use_joint_pd = true, use_feedforward = true, use_nlpd = true, use_relative = true;
};

enum class InteractionStatus : std::uint8_t { kOk, kNonFiniteInput };

struct InteractionOutput {
  std::array<Vector7, 2> tau;          // command after both clamps, N*m
  std::array<Vector7, 2> tau_request;  // before the clamps
  // What each joint delivers: tau plus the gravity a compensating backend adds itself; this total
  // is what the torque limits bound (a Panda's FCI limits the total joint torque).
  std::array<Vector7, 2> tau_total;
  std::array<Vector7, 2> tau_device_gravity;  // G(q) when the backend adds it, else 0
  // Contributions (for telemetry and tests).
  std::array<Vector7, 2> tau_coriolis, tau_gravity, tau_joint_pd, tau_feedforward, tau_nlpd,
      tau_relative;
  std::array<Vector6, 2> pose_error_W, nlpd_wrench_W;
  Vector6 relative_error_L = Vector6::Zero(), relative_wrench_L = Vector6::Zero();
  std::array<std::array<std::uint64_t, hal::kArmJoints>, 2> torque_clamp_count{},
      rate_clamp_count{};
  std::uint64_t cycles = 0, non_finite_cycles = 0;
  InteractionStatus status = InteractionStatus::kOk;
};

class InteractionController {
 public:
  // Init time. `system` must outlive the controller. Throws std::runtime_error naming the problem
  // (bad gains, missing hand frame, non-positive limits).
  void init(const model::BimanualSystem& system, const InteractionConfig& config);

  // Re-arms the NLPDs on the current errors and sets the rate limiter's last command.
  void reset(const InteractionInput& in, const std::array<Vector7, 2>& tau_last);

  // One control cycle. `out` keeps the clamp counters across calls: pass the same object.
  void step(const InteractionInput& in, InteractionOutput& out);

  const InteractionConfig& config() const { return config_; }
  const Nlpd6& nlpd(int arm) const { return nlpd_[arm]; }

 private:
  void armTerms(int s, const InteractionInput& in, InteractionOutput& out);
  void clampAndCount(InteractionOutput& out);

  const model::BimanualSystem* system_ = nullptr;
  model::BimanualData data_;
  InteractionConfig config_;
  std::array<int, 2> hand_{-1, -1};
  std::array<Nlpd6, 2> nlpd_;
  SaturatedPd joint_pd_;
  SaturatedPd6 relative_pd_;
  std::array<Vector7, 2> tau_last_{Vector7::Zero(), Vector7::Zero()};
  std::array<Vector7, 2> tau_limit_{Vector7::Zero(), Vector7::Zero()};
  // Per-cycle kinematics (members so that step() has no large stack frames).
  std::array<SE3, 2> X_W_hand_;
  std::array<Matrix6x7, 2> J_world_, J_local_;
  Matrix6x14 J_rel_ = Matrix6x14::Zero();
};

}  // namespace bimanual::fic
