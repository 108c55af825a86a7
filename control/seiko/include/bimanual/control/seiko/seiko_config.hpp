// Configuration of Task-Space SEIKO (defaults from the paper / the authors' implementation, see
// docs/seiko.md and config/seiko.yaml). Everything here may be changed at run time through
// Seiko::setConfig / setObjectModel / setGrasp; validation never allocates.
#pragma once

#include <Eigen/Core>

#include "bimanual/control/math/spatial.hpp"
#include "bimanual/control/seiko/contact_wrench_cone.hpp"
#include "bimanual/control/seiko/status.hpp"
#include "bimanual/hal/arm.hpp"

namespace bimanual::seiko {

// Joints of both arms, the q part of SEIKO's state: left arm then right arm.
inline constexpr int kJoints = hal::kArmCount * hal::kArmJoints;

using Vector14 = Eigen::Matrix<double, kJoints, 1>;

// The held object. Its frame O is aligned with the left hand frame L, origin at the CoM.
struct ObjectModel {
  double mass = 3.0;      // kg
  ContactParams contact;  // friction, pad half-sizes, normal force bounds (both hands)
};

// Weights of the least-squares cost terms (H = C^T W C). Units make each term's residual^2 * weight
// comparable; the defaults are the authors'.
struct SeikoWeights {
  double dq_regularisation_rate = 1e4;   // effective weight = rate * dt  (1/s * s), on Δq [rad]
  double dlambda_regularisation = 10.0;  // on Δλ [N, N*m]
  double posture = 2.5;                  // on joint posture error [rad]
  double hand_orientation = 100.0;       // on hand orientation error [rad]
  double hand_position = 1000.0;         // on hand position error [m]
  double torque = 1e-4;                  // on the linearised static joint torque [N*m]
  double wrench_target = 1.0;            // on hand wrench target error [N, N*m]
  double torque_excess = 1.0;            // on a torque beyond its limit [N*m] (pulls it back)
  double contact_excess = 0.01;  // soft fallback: on a contact row beyond its bound [N, N*m]
};

// SQP iterations per step() (one control cycle): at most max_iterations, fewer when an
// iteration's step is within both tolerances (|Δq|_inf in rad, |Δλ|_inf in N and N*m) or
// time_budget (s, CLOCK_MONOTONIC, 0: none) is spent. The joint velocity rows bound the whole
// cycle's Δq by dq_max * dt, however many iterations run: more iterations converge the plan, they
// never move it faster. The wrench tolerance is looser because the torque-minimisation term moves
// a held object's wrench distribution on by ~1e-3 N per iteration long after the joints have
// converged (its weight is small against the Δλ regularisation).
inline constexpr int kMaxSqpIterations = 32;
struct SqpBudget {
  int max_iterations = 1;
  double time_budget = 0.0;
  double joint_tolerance = 1e-6;   // rad
  double wrench_tolerance = 1e-2;  // N, N*m
};

struct SeikoConfig {
  double dt = 1e-3;  // s, the control period (sets the velocity bound dq_max * dt per cycle)
  SqpBudget sqp;

  SeikoWeights weights;
  double posture_error_clamp = 0.1;       // rad, per component
  double orientation_error_clamp = 0.01;  // rad, norm of the hand orientation error
  double position_error_clamp = 0.01;     // m, norm of the hand position error
  // Largest closure correction asked of one iteration (norm of the rotation part in rad and of the
  // position part in m). The closure error is O(|Δq|^2) in steady state; the clamp matters when a
  // grasp is set away from the current relative pose, which then is reached over several
  // iterations instead of making the QP infeasible under the velocity bounds.
  double closure_error_clamp = 1e-3;

  // Per-joint torque limit ratios (left 7 then right 7): |tau_i| <= ratio_i * tau_max_i.
  // The paper's experiments use 0.9 on both shoulders (joint 2).
  Vector14 torque_limit_ratio =
      (Vector14() << 1, 0.9, 1, 1, 1, 1, 1, 1, 0.9, 1, 1, 1, 1, 1).finished();

  // Widen a joint position bound (and a torque bound) to include the current value, so that a state
  // already outside it never makes the QP infeasible (it can only move back, never further out).
  // A torque outside its limit is also pulled back under by a cost term (weights.torque_excess).
  bool adaptive_joint_bounds = true;
  bool adaptive_torque_bounds = true;

  // The fraction of each configured torque limit the plan keeps in reserve for the interaction
  // controller's feedback terms, which the joints deliver on top of the plan: where a limit
  // binds, their transient took the delivered torque 1.4 % past it (box translation; 0.4 % box
  // rotation) with the plan on the limit itself. docs/seiko.md, "The torque the joints deliver".
  double torque_margin = 0.01;

  // Problem variants. Plain IK (for comparison) switches all three off: no torque rows, no object
  // equilibrium / contact rows, no torque or wrench terms in the cost; λ is then held by Δλ = 0.
  bool torque_limits = true;       // the 28 (one-sided) torque rows
  bool object_equilibrium = true;  // equilibrium equalities + the 36 contact rows
  bool torque_cost = true;         // torque-minimisation and wrench-target cost terms

  // After each step, re-project λ onto the exact (nonlinear) object equilibrium at the new q with
  // the minimum-norm wrench change. The linearised equilibrium leaves an O(|Δq|^2) residual (the
  // gravity direction rotates with the hands); the correction is of that order (~1e-5 N) and keeps
  // the residual at round-off. A second-order correction of our own, not in the paper.
  bool equilibrium_projection = true;

  bool warm_start = true;  // QP warm start from the previous iteration's active set

  // Bimanual mode: when a cycle's QP is infeasible, solve it once more with the rows that may give
  // (each pad's contact families, each joint's configured torque limit, up to the actuator's)
  // widened by the grasp check's elastic slacks, and pulled back towards their bounds by cost
  // terms: the object stays held and the plan moves back towards feasibility. Never the actuator
  // limits, the equilibrium or the kinematics. docs/seiko.md, "Degrading gracefully".
  bool soft_fallback = true;

  // A row counts as active when the solution is within this of a finite bound (diagnostic only).
  double active_tolerance = 1e-7;

  ObjectModel object;

  static SeikoConfig plainIk() {
    SeikoConfig c;
    c.torque_limits = false;
    c.object_equilibrium = false;
    c.torque_cost = false;
    return c;
  }
  // The object model without torque limits: equilibrium and contact rows kept, so λ stays a
  // physically consistent wrench distribution whose torques can be judged against the limits.
  static SeikoConfig withoutTorqueLimits() {
    SeikoConfig c;
    c.torque_limits = false;
    c.torque_cost = false;
    return c;
  }
};

// Grasp geometry, fixed while the object is held: the object's CoM in the left hand frame and the
// right hand's pose in the left hand frame.
struct GraspGeometry {
  Vector3 p_L_com = Vector3::Zero();  // m
  SE3 X_L_R;
};

// Ok when valid, else kInvalidValue with a static reason naming the offending field (real-time
// safe: the setters use them; the configuration reader adds the file and line).
Status validate(const SeikoConfig& config) noexcept;
Status validate(const ObjectModel& object) noexcept;
Status validate(const GraspGeometry& grasp) noexcept;

}  // namespace bimanual::seiko
