// Can the hands hold the object where they are? The static part of SEIKO's problem at a fixed q:
// wrenches λ = [λ_L; λ_R] with the object in equilibrium (6 rows, kept exact), inside both pads'
// contact wrench cones, and every joint's static torque within its configured limit. Solved
// elastically (phase 1): each family of a pad's rows (normal force, friction, centre of pressure,
// torsion) and each joint's torque rows get a slack s >= 0 that widens them, and the QP minimises
// the slacks. All slacks zero: the grasp can be held. Otherwise the largest slack names the limit
// that must give, in its own unit; the others that gave are counted. Fixed sizes, allocation-free
// after construction (the solver is a member). derivation: docs/seiko.md ("Refusing a grasp").
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "bimanual/control/qp/qp_solver.hpp"
#include "bimanual/control/seiko/contact_wrench_cone.hpp"
#include "bimanual/hal/arm.hpp"

namespace bimanual::seiko {

enum class GraspLimit : std::uint8_t {
  kNone = 0,          // holdable
  kNormalForce,       // a pad's f_min..f_max, N
  kFriction,          // a pad's friction pyramid, N
  kCentreOfPressure,  // a pad's centre of pressure inside the pad, N*m
  kTorsion,           // a pad's torsion about its normal, N*m
  kJointTorque,       // a joint's configured torque limit, N*m
  kUnsolved,          // the elastic QP itself failed (its status in `qp_status`)
};
const char* toString(GraspLimit limit) noexcept;  // "normal force", "friction", ...

// The family of contact row r (contact_wrench_cone.hpp): 0 normal force, 1 friction (rows 1-4),
// 2 centre of pressure (5-8), 3 torsion (9-16).
constexpr int contactFamilyOf(int r) noexcept { return r == 0 ? 0 : r <= 4 ? 1 : r <= 8 ? 2 : 3; }

struct GraspVerdict {
  GraspLimit limit = GraspLimit::kNone;
  std::int8_t hand = -1;    // 0 left, 1 right
  std::int8_t joint = -1;   // 0-6, kJointTorque only
  std::uint8_t others = 0;  // further families or joints that had to give
  qp::Status qp_status = qp::Status::kOptimal;
  double excess = 0.0;  // the largest slack: by how much the limit is exceeded (N or N*m)
  bool holdable() const { return limit == GraspLimit::kNone; }
};

// "left pad torsion over by 0.31 N*m", "right joint 2 torque over by 4.10 N*m (and 1 more)",
// "holdable". Writes at most n bytes (NUL-terminated); returns the text's length.
std::size_t describe(const GraspVerdict& verdict, char* out, std::size_t n) noexcept;

// The problem at one state. A_lambda λ + b = 0 is the object's equilibrium; arm h's static torque
// is tau0[h] + J_local[h]^T λ_h (tau0: the torque at λ_h = 0); |it| <= limit[h]. A joint's slack
// is at most slack_cap[h] (N*m; infinite: the check says by how much a limit must give, however
// much; the actuator's limit - limit[h]: the soft fallback's check, which may not go beyond it and
// is infeasible, kUnsolved, where the actuators cannot hold the object).
struct GraspProblem {
  Eigen::Matrix<double, 6, 12> A_lambda = Eigen::Matrix<double, 6, 12>::Zero();
  Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, hal::kArmJoints> J_local[2];
  hal::JointVector tau0[2], limit[2];
  hal::JointVector slack_cap[2] = {
      hal::JointVector::Constant(std::numeric_limits<double>::infinity()),
      hal::JointVector::Constant(std::numeric_limits<double>::infinity())};
  ContactParams contact;
};

class GraspChecker {
 public:
  static constexpr int kFamilies = 4;                                                   // per pad
  static constexpr int kSlacks = 2 * kFamilies + 2 * hal::kArmJoints;                   // 22
  static constexpr int kVars = 12 + kSlacks;                                            // 34
  static constexpr int kRows = 2 * (kContactRows + 1) + 4 * hal::kArmJoints + kSlacks;  // 86
  using Solver = qp::Solver<kVars, 6, kRows>;

  // A slack below this (N or N*m) is zero: the limit holds.
  static constexpr double kTolerance = 1e-4;

  GraspVerdict check(const GraspProblem& p) noexcept;
  // The wrenches of the last check (the elastic solution; feasible where holdable).
  const Eigen::Matrix<double, 12, 1>& lambda() const { return lambda_; }
  // The last check's slacks: by how much pad `hand`'s family (contactFamilyOf) or arm `hand`'s
  // joint had to widen (N or N*m, >= 0).
  double padSlack(int hand, int family) const { return slack_(kFamilies * hand + family); }
  double jointSlack(int hand, int joint) const {
    return slack_(2 * kFamilies + hal::kArmJoints * hand + joint);
  }

 private:
  void build(const GraspProblem& p) noexcept;
  GraspVerdict verdict() const noexcept;

  Solver::ProblemType qp_;
  Solver solver_;
  Eigen::Matrix<double, 12, 1> lambda_ = Eigen::Matrix<double, 12, 1>::Zero();
  Eigen::Matrix<double, kSlacks, 1> slack_ = Eigen::Matrix<double, kSlacks, 1>::Zero();
};

}  // namespace bimanual::seiko
