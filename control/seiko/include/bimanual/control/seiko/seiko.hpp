// Task-Space SEIKO (paper §III-C): turns an object target pose, possibly infeasible, into a desired
// state x = [q (14); λ_L (6); λ_R (6)] that respects joint, torque and contact limits. Each step()
// is one control cycle of SQP iterations (SeikoConfig::sqp): linearise at x, solve one QP
// (qp::Problem<26, 12, 62>) for Δx, x += Δx, until the step is small, the iteration cap or the
// time budget; the joint velocity rows bound the cycle's whole Δq.
// q = [q_left; q_right] (rad); λ_h is the wrench hand h applies ON THE OBJECT, [torque; force]
// (N*m, N) in hand frame h (panda_pad_contact), compression f_z > 0; the object frame O has L's
// axes, origin at the CoM. On failure (QP not optimal, or Δx not finite) Δx = 0: the state is held
// (from the cycle's first iteration; a later iteration's failure keeps the earlier ones' progress)
// and the status is in the output. The constructor is init-time and throws; after it, setters
// (which return a Status) and step() never allocate, throw or do I/O (except a QP observer, a
// diagnostic hook, if set).
// derivation: docs/seiko.md (the QP's rows and cost, the contact wrench cone).
#pragma once

#include <cstdint>

#include "bimanual/control/model/algorithms.hpp"
#include "bimanual/control/qp/qp_problem.hpp"
#include "bimanual/control/qp/qp_solver.hpp"
#include "bimanual/control/seiko/contact_wrench_cone.hpp"
#include "bimanual/control/seiko/grasp_check.hpp"
#include "bimanual/control/seiko/seiko_config.hpp"
#include "bimanual/control/seiko/status.hpp"

namespace bimanual::seiko {

inline constexpr int kVars = kJoints + 12;  // 26
inline constexpr int kEqRows = 12;
inline constexpr int kJointRows = kJoints;                                     // 14 double-sided
inline constexpr int kTorqueRows = kJoints;                                    // 14 double-sided
inline constexpr int kIneqRows = kJointRows + kTorqueRows + 2 * kContactRows;  // 62
inline constexpr int kTorqueRow0 = kJointRows;
inline constexpr int kContactRow0 = kJointRows + kTorqueRows;
inline constexpr int kLambdaL = kJoints;      // index of Δλ_L in Δx
inline constexpr int kLambdaR = kJoints + 6;  // index of Δλ_R in Δx

using Vector7 = hal::JointVector;
using Vector26 = Eigen::Matrix<double, kVars, 1>;
using SeikoQp = qp::Problem<kVars, kEqRows, kIneqRows>;
using SeikoSolver = qp::Solver<kVars, kEqRows, kIneqRows>;

enum Hand : int { kLeft = 0, kRight = 1 };
enum class Mode : std::uint8_t { kBimanual, kIndependent };

// Why a cycle's SQP iterations stopped. kSoftFallback: the first QP was infeasible and the soft
// one (SeikoConfig::soft_fallback) moved the plan.
enum class SqpStop : std::uint8_t {
  kConverged,
  kIterationCap,
  kTimeBudget,
  kFailed,
  kSoftFallback
};
const char* toString(SqpStop stop) noexcept;

struct SeikoOutput {
  // The cycle's first QP (or the soft one) optimal and finite: the plan moved.
  bool success = false;
  bool soft = false;  // the plan moved by the soft fallback (limits that may give gave)
  int consecutive_soft = 0;
  qp::Status qp_status = qp::Status::kOptimal;  // of the cycle's last QP
  int qp_iterations = 0;                        // active-set iterations, all QPs of the cycle
  int sqp_iterations = 0;                       // QPs solved this cycle
  SqpStop sqp_stop = SqpStop::kIterationCap;
  // The cycle's last iteration's step (the convergence test): |Δq|_inf (rad), |Δλ|_inf (N, N*m).
  double last_step_q = 0.0, last_step_lambda = 0.0;
  int active_constraints = 0;   // equalities + active inequalities at the QP solution
  int active_inequalities = 0;  // inequality rows held at a bound
  int consecutive_failures = 0;
  double step_norm = 0.0;    // |Δx|_inf over the whole cycle (0 on failure)
  double step_norm_q = 0.0;  // |Δq|_inf over the whole cycle, rad (0 on failure)
  // All evaluated at the new (or held) state:
  double equilibrium_residual = 0.0;  // |e(x)|_inf, N and N*m (bimanual mode)
  double closure_error = 0.0;         // |relative pose error|_inf, rad and m
  SE3 X_W_O;                          // adapted object pose (left hand FK + grasp)
  SE3 X_W_L, X_W_R;
  Vector6 lambda_L = Vector6::Zero(), lambda_R = Vector6::Zero();
  Vector7 tau_L = Vector7::Zero(), tau_R = Vector7::Zero();
  // Bimanual mode, on a failed or soft step: which limits conflict at the held state
  // (checkGrasp()); holdable otherwise.
  GraspVerdict diagnosis;
  // Time (CLOCK_MONOTONIC), summed over the cycle's iterations: building the QPs, solving them,
  // and linearising at the new states.
  std::int64_t build_ns = 0, solve_ns = 0, linearise_ns = 0;
};

// Diagnostic hook called with every QP just before it is solved (e.g. to record it to a file).
// Not real-time safe in general; leave unset in the control loop.
using QpObserver = void (*)(void* user, const SeikoQp& problem);

class Seiko {
 public:
  // Init-time (copies the models, may allocate): both arm models must carry the operational frame
  // `hand_frame`. The state starts at mid-range joints, zero wrenches, targets at the current
  // poses, in independent mode (no object held until setGrasp* and setMode(kBimanual)). Throws
  // std::runtime_error naming the missing hand frame or the invalid configuration field.
  Seiko(const model::ArmModel& left, const model::ArmModel& right, const SeikoConfig& config = {},
        const char* hand_frame = "panda_pad_contact");

  // ---- state and targets (all validated; a refused value is named in the Status and the old
  // value is kept) -------------------------------------------------------------------------------
  Status setState(const Vector14& q, const Vector6& lambda_L, const Vector6& lambda_R) noexcept;
  Status setConfig(const SeikoConfig& config) noexcept;
  Status setObjectModel(const ObjectModel& object) noexcept;
  Status setGrasp(const GraspGeometry& grasp) noexcept;
  // Grasp from the current hand poses: X_L_R from forward kinematics, CoM at p_L_com.
  Status setGraspFromState(const Vector3& p_L_com) noexcept;
  void setMode(Mode mode) noexcept;  // cannot fail
  Status setObjectTarget(const SE3& X_W_O_target) noexcept;
  Status setHandTarget(Hand hand, const SE3& X_W_target) noexcept;  // independent mode
  Status setWrenchTarget(Hand hand, const Vector6& lambda_target) noexcept;
  void clearWrenchTarget(Hand hand) noexcept;
  Status setPostureTarget(const Vector14& q_posture) noexcept;
  void setQpObserver(QpObserver observer, void* user) {
    observer_ = observer;
    observer_user_ = user;
  }

  // Can the hands hold the object at the current state with the current grasp (setGrasp*)? The
  // elastic static check of grasp_check.hpp, with the configured torque limits. Real-time safe.
  GraspVerdict checkGrasp() noexcept;

  // ---- one control cycle of SQP iterations ------------------------------------------------------
  const SeikoOutput& step();

  // Builds the cycle's first QP at the current state without solving (exposed for tests): the
  // current q becomes the start of the cycle the velocity rows are measured from.
  void buildProblem();
  const SeikoQp& problem() const { return qp_; }

  // ---- current state and nonlinear functions (at the current state) ----------------------------
  const Vector14& q() const { return q_; }
  const Vector6& lambda(Hand h) const { return lambda_[h]; }
  Vector26 stateVector() const;
  const SeikoConfig& config() const { return config_; }
  const GraspGeometry& grasp() const { return grasp_; }
  const SE3& objectTarget() const { return X_W_O_target_; }
  const Vector14& postureTarget() const { return q_posture_; }
  Mode mode() const { return mode_; }
  const SeikoOutput& output() const { return out_; }
  const SE3& handPose(Hand h) const { return arm_[h].X_W_hand; }
  const Vector7& staticTorque(Hand h) const { return arm_[h].tau; }
  SE3 objectPose() const;               // X_W_O from the left hand and the grasp
  Vector6 equilibriumResidual() const;  // e(x), [torque; force] in O
  Vector6 closureError() const;         // [rotation log; position] of X_L_R vs the grasp
  const SeikoSolver& solver() const { return solver_; }

 private:
  struct ArmCache {
    SE3 X_W_hand;
    Eigen::Matrix<double, 6, hal::kArmJoints> J_world, J_local;
    Vector7 tau;
    Eigen::Matrix<double, hal::kArmJoints, hal::kArmJoints> dtau_dq;
    Eigen::Matrix<double, 3, hal::kArmJoints> dRTg_dq;  // d(R_W_hand^T g_W)/dq, unit mass
  };

  void linearise();
  // The grasp check at the current state; within_actuators: the joints' slacks capped at the
  // actuators' limits (the soft fallback's question).
  GraspVerdict checkGrasp(bool within_actuators) noexcept;
  bool iterate();  // one SQP iteration at the current state: build, solve, apply; false on failure
  bool softFallbackApplies() const;
  bool iterateSoft();  // the soft QP once (the grasp check's slacks); false on failure
  void buildQp();      // the QP at the current state, velocity rows from q_cycle_
  void finishCycle(bool moved, SqpStop stop, const Vector26& x_start, bool diagnosed);
  void projectOntoEquilibrium();
  void buildCost();
  void buildEqualities();
  void buildInequalities();
  void addTorqueExcessCost(int h);
  void addContactExcessCost(int h);
  void widenSoftContact(int h, ContactRowVector& lo, ContactRowVector& hi) const;
  double softTorqueLimit(int i) const;
  double torqueLimit(int i) const;  // joint i of both arms as planned (the margin off), N*m
  SE3 handTarget(Hand h) const;
  Vector3 gravityInObject() const;  // f_g(q) / m, averaged estimate

  model::ArmModel model_[2];
  model::ArmData data_[2];
  int hand_frame_[2] = {-1, -1};

  SeikoConfig config_;
  GraspGeometry grasp_;
  Mode mode_ = Mode::kIndependent;  // no object until a grasp is set
  bool soft_ = false;               // building the soft fallback's QP

  Vector14 q_ = Vector14::Zero();
  Vector14 q_cycle_ = Vector14::Zero();  // q at the start of the cycle (the velocity rows' origin)
  Vector6 lambda_[2] = {Vector6::Zero(), Vector6::Zero()};
  SE3 X_W_O_target_;
  SE3 X_W_hand_target_[2];
  Vector6 wrench_target_[2] = {Vector6::Zero(), Vector6::Zero()};
  bool has_wrench_target_[2] = {false, false};
  Vector14 q_posture_ = Vector14::Zero();

  ArmCache arm_[2];
  ContactRowMatrix contact_A_;
  ContactRowVector contact_lo_, contact_hi_;

  SeikoQp qp_;
  SeikoSolver solver_;
  GraspProblem grasp_problem_;
  GraspChecker grasp_checker_;
  Vector26 dx_ = Vector26::Zero();
  SeikoOutput out_;
  QpObserver observer_ = nullptr;
  void* observer_user_ = nullptr;
};

}  // namespace bimanual::seiko
