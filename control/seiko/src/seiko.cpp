// Task-Space SEIKO: linearisation, QP assembly, solve and integration (docs/seiko.md has the
// formulation). Everything after the constructor is fixed-size and allocation-free.
#include "bimanual/control/seiko/seiko.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "bimanual/control/math/lie.hpp"
#include "bimanual/hal/clock.hpp"

namespace bimanual::seiko {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Vector3 clampNorm(const Vector3& v, double max_norm) {
  const double n = v.norm();
  return n > max_norm ? Vector3(v * (max_norm / n)) : v;
}

bool isRigid(const SE3& X) { return X.p.allFinite() && lie::isRotation(X.R); }

// The soft fallback widens a family of rows by the elastic check's slack, with a margin for the
// joints' motion within the cycle (N or N*m).
double softWidening(double slack) { return 1.05 * slack + 0.05; }

}  // namespace

Seiko::Seiko(const model::ArmModel& left, const model::ArmModel& right, const SeikoConfig& config,
             const char* hand_frame)
    : model_{left, right} {
  for (int h = 0; h < 2; ++h) {
    hand_frame_[h] = model_[h].frameIndex(hand_frame);
    if (hand_frame_[h] < 0) {
      throw std::runtime_error(std::string("Seiko: the ") + (h == 0 ? "left" : "right") +
                               " arm model has no operational hand frame '" + hand_frame + "'");
    }
  }
  if (const Status s = validate(config); !s.ok()) {
    throw std::runtime_error(std::string("Seiko: ") + s.reason());
  }
  config_ = config;
  contactWrenchConeRows(config_.object.contact, contact_A_, contact_lo_, contact_hi_);
  q_ << 0.5 * (model_[0].q_min + model_[0].q_max), 0.5 * (model_[1].q_min + model_[1].q_max);
  q_posture_ = q_;
  linearise();
  X_W_hand_target_[kLeft] = arm_[kLeft].X_W_hand;
  X_W_hand_target_[kRight] = arm_[kRight].X_W_hand;
  grasp_.X_L_R = arm_[kLeft].X_W_hand.inverse() * arm_[kRight].X_W_hand;
  X_W_O_target_ = objectPose();
  out_.X_W_O = X_W_O_target_;
  out_.X_W_L = arm_[kLeft].X_W_hand;
  out_.X_W_R = arm_[kRight].X_W_hand;
}

// ---- setters --------------------------------------------------------------------------------

Status Seiko::setState(const Vector14& q, const Vector6& lambda_L,
                       const Vector6& lambda_R) noexcept {
  if (!q.allFinite()) return {StatusCode::kNonFinite, "Seiko::setState: q has a non-finite entry"};
  if (!lambda_L.allFinite() || !lambda_R.allFinite()) {
    return {StatusCode::kNonFinite, "Seiko::setState: a wrench has a non-finite entry"};
  }
  q_ = q;
  lambda_[kLeft] = lambda_L;
  lambda_[kRight] = lambda_R;
  linearise();
  solver_.resetWarmStart();
  return Status::Ok();
}

Status Seiko::setConfig(const SeikoConfig& config) noexcept {
  if (const Status s = validate(config); !s.ok()) return s;
  config_ = config;
  contactWrenchConeRows(config_.object.contact, contact_A_, contact_lo_, contact_hi_);
  solver_.resetWarmStart();
  return Status::Ok();
}

Status Seiko::setObjectModel(const ObjectModel& object) noexcept {
  if (const Status s = validate(object); !s.ok()) return s;
  config_.object = object;
  contactWrenchConeRows(config_.object.contact, contact_A_, contact_lo_, contact_hi_);
  return Status::Ok();
}

Status Seiko::setGrasp(const GraspGeometry& grasp) noexcept {
  if (const Status s = validate(grasp); !s.ok()) return s;
  grasp_ = grasp;
  return Status::Ok();
}

Status Seiko::setGraspFromState(const Vector3& p_L_com) noexcept {
  GraspGeometry g;
  g.p_L_com = p_L_com;
  g.X_L_R = arm_[kLeft].X_W_hand.inverse() * arm_[kRight].X_W_hand;
  return setGrasp(g);
}

void Seiko::setMode(Mode mode) noexcept {
  if (mode != mode_) solver_.resetWarmStart();
  mode_ = mode;
}

Status Seiko::setObjectTarget(const SE3& X_W_O_target) noexcept {
  if (!isRigid(X_W_O_target)) {
    return {StatusCode::kInvalidPose,
            "Seiko::setObjectTarget: X_W_O_target is non-finite or not a rigid transform"};
  }
  X_W_O_target_ = X_W_O_target;
  return Status::Ok();
}

Status Seiko::setHandTarget(Hand hand, const SE3& X_W_target) noexcept {
  if (!isRigid(X_W_target)) {
    return {StatusCode::kInvalidPose,
            "Seiko::setHandTarget: X_W_target is non-finite or not a rigid transform"};
  }
  X_W_hand_target_[hand] = X_W_target;
  return Status::Ok();
}

Status Seiko::setWrenchTarget(Hand hand, const Vector6& lambda_target) noexcept {
  if (!lambda_target.allFinite()) {
    return {StatusCode::kNonFinite, "Seiko::setWrenchTarget: non-finite wrench"};
  }
  wrench_target_[hand] = lambda_target;
  has_wrench_target_[hand] = true;
  return Status::Ok();
}

void Seiko::clearWrenchTarget(Hand hand) noexcept {
  has_wrench_target_[hand] = false;
  wrench_target_[hand].setZero();
}

Status Seiko::setPostureTarget(const Vector14& q_posture) noexcept {
  if (!q_posture.allFinite()) {
    return {StatusCode::kNonFinite, "Seiko::setPostureTarget: non-finite joint position"};
  }
  q_posture_ = q_posture;
  return Status::Ok();
}

// ---- nonlinear functions --------------------------------------------------------------------

Vector26 Seiko::stateVector() const {
  Vector26 x;
  x << q_, lambda_[kLeft], lambda_[kRight];
  return x;
}

SE3 Seiko::objectPose() const {
  return arm_[kLeft].X_W_hand * SE3{Matrix3::Identity(), grasp_.p_L_com};
}

Vector3 Seiko::gravityInObject() const {
  const Vector3& g_W = model_[kLeft].gravity_W;
  return 0.5 * (arm_[kLeft].X_W_hand.R.transpose() * g_W +
                grasp_.X_L_R.R * (arm_[kRight].X_W_hand.R.transpose() * g_W));
}

Vector6 Seiko::equilibriumResidual() const {
  const SE3 X_O_L{Matrix3::Identity(), -grasp_.p_L_com};
  const SE3 X_O_R = X_O_L * grasp_.X_L_R;
  Vector6 e =
      lie::wrenchTransform(X_O_L) * lambda_[kLeft] + lie::wrenchTransform(X_O_R) * lambda_[kRight];
  e.tail<3>() += config_.object.mass * gravityInObject();
  return e;
}

Vector6 Seiko::closureError() const {
  const SE3 X_L_R = arm_[kLeft].X_W_hand.inverse() * arm_[kRight].X_W_hand;
  Vector6 e;
  e.head<3>() = lie::so3Log(X_L_R.R * grasp_.X_L_R.R.transpose());
  e.tail<3>() = X_L_R.p - grasp_.X_L_R.p;
  return e;
}

SE3 Seiko::handTarget(Hand h) const {
  if (mode_ == Mode::kIndependent) return X_W_hand_target_[h];
  const SE3 X_W_L = X_W_O_target_ * SE3{Matrix3::Identity(), -grasp_.p_L_com};
  return h == kLeft ? X_W_L : X_W_L * grasp_.X_L_R;
}

// ---- linearisation --------------------------------------------------------------------------

void Seiko::linearise() {
  for (int h = 0; h < 2; ++h) {
    const model::ArmModel& m = model_[h];
    model::ArmData& d = data_[h];
    ArmCache& a = arm_[h];
    const Vector7 qh = q_.segment<hal::kArmJoints>(hal::kArmJoints * h);
    // The model takes the external wrench on the robot: the hand's reaction, -λ_h.
    const Vector6 lambda_on_robot = -lambda_[h];
    model::staticTorque(m, d, qh, hand_frame_[h], lambda_on_robot, a.tau);
    model::staticTorqueDerivative(m, d, qh, hand_frame_[h], lambda_on_robot, a.dtau_dq);
    model::forwardKinematics(m, d, qh);
    a.X_W_hand = model::framePose(m, d, hand_frame_[h]);
    model::frameJacobianWorld(m, d, hand_frame_[h], a.J_world);
    model::frameJacobianLocal(m, d, hand_frame_[h], a.J_local);
    model::rotatedVectorDerivative(m, d, hand_frame_[h], model_[kLeft].gravity_W, a.dRTg_dq);
  }
}

void Seiko::projectOntoEquilibrium() {
  // e(q, λ) is linear in λ: e = A_λ λ + m f_g(q). Minimum-norm δλ with A_λ δλ = -e.
  const SE3 X_O_L{Matrix3::Identity(), -grasp_.p_L_com};
  const SE3 X_O_R = X_O_L * grasp_.X_L_R;
  Eigen::Matrix<double, 6, 12> A;
  A << lie::wrenchTransform(X_O_L), lie::wrenchTransform(X_O_R);
  const Matrix6 AAT = A * A.transpose();
  const Vector6 y = AAT.llt().solve(-equilibriumResidual());
  const Eigen::Matrix<double, 12, 1> dl = A.transpose() * y;
  if (!dl.allFinite()) return;
  for (int h = 0; h < 2; ++h) {
    lambda_[h] += dl.segment<6>(6 * h);
    // tau = G + J^T λ is linear in λ; dtau/dq changes by a negligible O(|δλ|) amount.
    arm_[h].tau.noalias() += arm_[h].J_local.transpose() * dl.segment<6>(6 * h);
  }
}

GraspVerdict Seiko::checkGrasp() noexcept { return checkGrasp(false); }

GraspVerdict Seiko::checkGrasp(bool within_actuators) noexcept {
  if (!config_.object_equilibrium) return GraspVerdict{};  // plain IK: no object to hold
  GraspProblem& p = grasp_problem_;
  const SE3 X_O_L{Matrix3::Identity(), -grasp_.p_L_com};
  const SE3 X_O_R = X_O_L * grasp_.X_L_R;
  p.A_lambda << lie::wrenchTransform(X_O_L), lie::wrenchTransform(X_O_R);
  p.b.head<3>().setZero();
  p.b.tail<3>() = config_.object.mass * gravityInObject();
  for (int h = 0; h < 2; ++h) {
    p.J_local[h] = arm_[h].J_local;
    p.tau0[h].noalias() = arm_[h].tau - arm_[h].J_local.transpose() * lambda_[h];
    for (int j = 0; j < hal::kArmJoints; ++j) {
      p.limit[h](j) = config_.torque_limits ? torqueLimit(hal::kArmJoints * h + j) : kInf;
      p.slack_cap[h](j) = within_actuators && config_.torque_limits
                              ? std::max(model_[h].tau_max(j) - p.limit[h](j), 0.0)
                              : kInf;
    }
  }
  p.contact = config_.object.contact;
  return grasp_checker_.check(p);
}

// ---- QP assembly ----------------------------------------------------------------------------

void Seiko::buildProblem() {
  q_cycle_ = q_;
  buildQp();
}

void Seiko::buildQp() {
  buildCost();
  buildEqualities();
  buildInequalities();
}

void Seiko::buildCost() {
  auto& H = qp_.H;
  auto& g = qp_.g;
  const SeikoWeights& w = config_.weights;
  H.setZero();
  g.setZero();

  const double w_dq = w.dq_regularisation_rate * config_.dt;
  H.diagonal().head<kJoints>().setConstant(w_dq + w.posture);
  H.diagonal().tail<12>().setConstant(w.dlambda_regularisation);
  const Vector14 posture_error = (q_posture_ - q_)
                                     .cwiseMax(-config_.posture_error_clamp)
                                     .cwiseMin(config_.posture_error_clamp);
  g.head<kJoints>() = -w.posture * posture_error;

  Vector6 W_pose;
  W_pose << Vector3::Constant(w.hand_orientation), Vector3::Constant(w.hand_position);
  for (int h = 0; h < 2; ++h) {
    const ArmCache& a = arm_[h];
    const int iq = hal::kArmJoints * h;
    const int il = kLambdaL + 6 * h;
    const SE3 target = handTarget(static_cast<Hand>(h));
    Vector6 e;
    e.head<3>() = clampNorm(lie::so3Log(target.R * a.X_W_hand.R.transpose()),
                            config_.orientation_error_clamp);
    e.tail<3>() = clampNorm(target.p - a.X_W_hand.p, config_.position_error_clamp);
    const Eigen::Matrix<double, 6, hal::kArmJoints> WJ = W_pose.asDiagonal() * a.J_world;
    H.block<hal::kArmJoints, hal::kArmJoints>(iq, iq).noalias() += a.J_world.transpose() * WJ;
    g.segment<hal::kArmJoints>(iq).noalias() -= WJ.transpose() * e;

    if (!config_.torque_cost) continue;
    // Torque minimisation: rows [dtau/dq, J^T] on [Δq_h; Δλ_h], target -tau.
    const double wt = w.torque;
    const Eigen::Matrix<double, hal::kArmJoints, 6> JT = a.J_local.transpose();
    H.block<hal::kArmJoints, hal::kArmJoints>(iq, iq).noalias() +=
        wt * a.dtau_dq.transpose() * a.dtau_dq;
    const Eigen::Matrix<double, hal::kArmJoints, 6> Hql = wt * a.dtau_dq.transpose() * JT;
    H.block<hal::kArmJoints, 6>(iq, il) += Hql;
    H.block<6, hal::kArmJoints>(il, iq) += Hql.transpose();
    H.block<6, 6>(il, il).noalias() += wt * JT.transpose() * JT;
    g.segment<hal::kArmJoints>(iq).noalias() += wt * a.dtau_dq.transpose() * a.tau;
    g.segment<6>(il).noalias() += wt * JT.transpose() * a.tau;

    addTorqueExcessCost(h);
    if (soft_) addContactExcessCost(h);
    if (mode_ == Mode::kBimanual && has_wrench_target_[h]) {
      H.block<6, 6>(il, il).diagonal().array() += w.wrench_target;
      g.segment<6>(il) -= w.wrench_target * (wrench_target_[h] - lambda_[h]);
    }
  }
}

double Seiko::torqueLimit(int i) const {
  const int h = i / hal::kArmJoints;
  return (1.0 - config_.torque_margin) * config_.torque_limit_ratio(i) *
         model_[h].tau_max(i % hal::kArmJoints);
}

// A torque beyond its limit (the adaptive bound only stops it going further out) is
// pulled back under: a least-squares row [dtau/dq, J^T] on [Δq_h; Δλ_h] towards the limit.
void Seiko::addTorqueExcessCost(int h) {
  if (!config_.torque_limits || !config_.adaptive_torque_bounds) return;
  const ArmCache& a = arm_[h];
  const int iq = hal::kArmJoints * h;
  const int il = kLambdaL + 6 * h;
  for (int j = 0; j < hal::kArmJoints; ++j) {
    const double limit = torqueLimit(iq + j);
    const double tau = a.tau(j);
    if (std::abs(tau) <= limit) continue;
    const double target = std::copysign(limit, tau) - tau;  // the Δtau that reaches the limit
    const Eigen::Matrix<double, 1, hal::kArmJoints> rq = a.dtau_dq.row(j);
    const Eigen::Matrix<double, 1, 6> rl = a.J_local.col(j).transpose();
    const double w = config_.weights.torque_excess;
    qp_.H.block<hal::kArmJoints, hal::kArmJoints>(iq, iq).noalias() += w * rq.transpose() * rq;
    qp_.H.block<hal::kArmJoints, 6>(iq, il).noalias() += w * rq.transpose() * rl;
    qp_.H.block<6, hal::kArmJoints>(il, iq).noalias() += w * rl.transpose() * rq;
    qp_.H.block<6, 6>(il, il).noalias() += w * rl.transpose() * rl;
    qp_.g.segment<hal::kArmJoints>(iq).noalias() -= (w * target) * rq.transpose();
    qp_.g.segment<6>(il).noalias() -= (w * target) * rl.transpose();
  }
}

// The soft fallback (docs/seiko.md, "Degrading gracefully"): a contact row beyond its own bound
// is pulled back towards it, like a torque beyond its limit.
void Seiko::addContactExcessCost(int h) {
  const int il = kLambdaL + 6 * h;
  const ContactRowVector v = contact_A_ * lambda_[h];
  const double w = config_.weights.contact_excess;
  for (int r = 0; r < kContactRows; ++r) {
    const double target = v(r) < contact_lo_(r)   ? contact_lo_(r) - v(r)
                          : v(r) > contact_hi_(r) ? contact_hi_(r) - v(r)
                                                  : 0.0;
    if (target == 0.0) continue;
    const Eigen::Matrix<double, 1, 6> a = contact_A_.row(r);
    qp_.H.block<6, 6>(il, il).noalias() += w * a.transpose() * a;
    qp_.g.segment<6>(il).noalias() -= (w * target) * a.transpose();
  }
}

// A widened bound never excludes the current value.
void Seiko::widenSoftContact(int h, ContactRowVector& lo, ContactRowVector& hi) const {
  for (int r = 0; r < kContactRows; ++r) {
    const double w = softWidening(grasp_checker_.padSlack(h, contactFamilyOf(r)));
    lo(r) = std::min(lo(r) - w, 0.0);
    hi(r) = std::max(hi(r) + w, 0.0);
  }
}

// The configured limit widened by the check's slack, never beyond the actuator's.
double Seiko::softTorqueLimit(int i) const {
  const int h = i / hal::kArmJoints, j = i % hal::kArmJoints;
  return std::min(torqueLimit(i) + softWidening(grasp_checker_.jointSlack(h, j)),
                  model_[h].tau_max(j));
}

void Seiko::buildEqualities() {
  auto& A = qp_.A_eq;
  auto& b = qp_.b_eq;
  A.setZero();
  if (mode_ == Mode::kIndependent) {
    // Each hand's wrench is held at its target (zero without one): λ_h + Δλ_h = target_h.
    for (int h = 0; h < 2; ++h) {
      A.block<6, 6>(6 * h, kLambdaL + 6 * h).setIdentity();
      b.segment<6>(6 * h) = wrench_target_[h] - lambda_[h];
    }
    return;
  }
  if (config_.object_equilibrium) {
    const SE3 X_O_L{Matrix3::Identity(), -grasp_.p_L_com};
    const SE3 X_O_R = X_O_L * grasp_.X_L_R;
    const double m = config_.object.mass;
    A.block<6, 6>(0, kLambdaL) = lie::wrenchTransform(X_O_L);
    A.block<6, 6>(0, kLambdaR) = lie::wrenchTransform(X_O_R);
    A.block<3, hal::kArmJoints>(3, 0) = (0.5 * m) * arm_[kLeft].dRTg_dq;
    A.block<3, hal::kArmJoints>(3, hal::kArmJoints).noalias() =
        (0.5 * m) * grasp_.X_L_R.R * arm_[kRight].dRTg_dq;
    b.head<6>() = -equilibriumResidual();
  } else {
    // Plain IK: no object model; the left wrench is frozen (the right one by its regularisation).
    A.block<6, 6>(0, kLambdaL).setIdentity();
    b.head<6>().setZero();
  }

  // Kinematic closure: relative twist of R w.r.t. L in L axes,
  //   omega_rel = R_W_L^T (J_R,w dq_R - J_L,w dq_L),
  //   v_rel = R_W_L^T (J_R,v dq_R - J_L,v dq_L + S(p_R - p_L) J_L,w dq_L).
  const ArmCache& L = arm_[kLeft];
  const ArmCache& R = arm_[kRight];
  const Matrix3 RT = L.X_W_hand.R.transpose();
  const Matrix3 RT_S = RT * skew(R.X_W_hand.p - L.X_W_hand.p);
  A.block<3, hal::kArmJoints>(6, 0).noalias() = -RT * L.J_world.topRows<3>();
  A.block<3, hal::kArmJoints>(6, hal::kArmJoints).noalias() = RT * R.J_world.topRows<3>();
  A.block<3, hal::kArmJoints>(9, 0).noalias() =
      RT_S * L.J_world.topRows<3>() - RT * L.J_world.bottomRows<3>();
  A.block<3, hal::kArmJoints>(9, hal::kArmJoints).noalias() = RT * R.J_world.bottomRows<3>();
  const Vector6 e = closureError();
  b.segment<3>(6) = -clampNorm(e.head<3>(), config_.closure_error_clamp);
  b.segment<3>(9) = -clampNorm(e.tail<3>(), config_.closure_error_clamp);
}

void Seiko::buildInequalities() {
  auto& C = qp_.C;
  auto& lb = qp_.lb;
  auto& ub = qp_.ub;
  C.setZero();
  const bool adaptive_q = config_.adaptive_joint_bounds;
  const bool adaptive_tau = config_.adaptive_torque_bounds;

  for (int h = 0; h < 2; ++h) {
    const model::ArmModel& m = model_[h];
    const ArmCache& a = arm_[h];
    const int iq = hal::kArmJoints * h;
    for (int j = 0; j < hal::kArmJoints; ++j) {
      const int i = iq + j;
      const double q = q_(i);
      // The velocity bound holds over the cycle: Δq of this iteration plus the earlier ones'.
      const double step = m.dq_max(j) * config_.dt;
      const double moved = q - q_cycle_(i);
      double lo = std::max(m.q_min(j) - q, -step - moved);
      double hi = std::min(m.q_max(j) - q, step - moved);
      if (adaptive_q) {
        lo = std::min(lo, 0.0);
        hi = std::max(hi, 0.0);
      }
      C(i, i) = 1.0;
      lb(i) = lo;
      ub(i) = hi;

      const int it = kTorqueRow0 + i;
      if (!config_.torque_limits) {
        lb(it) = -kInf;
        ub(it) = kInf;
        continue;
      }
      const double limit = soft_ ? softTorqueLimit(i) : torqueLimit(i);
      const double tau = a.tau(j);
      double tlo = -limit - tau;
      double thi = limit - tau;
      // The soft QP never lets a torque stay beyond the actuator's limit.
      if (adaptive_tau && !(soft_ && std::abs(tau) > m.tau_max(j))) {
        tlo = std::min(tlo, 0.0);
        thi = std::max(thi, 0.0);
      }
      lb(it) = tlo;
      ub(it) = thi;
    }
    if (config_.torque_limits) {
      C.block<hal::kArmJoints, hal::kArmJoints>(kTorqueRow0 + iq, iq) = a.dtau_dq;
      C.block<hal::kArmJoints, 6>(kTorqueRow0 + iq, kLambdaL + 6 * h) = a.J_local.transpose();
    }

    const int ic = kContactRow0 + kContactRows * h;
    const bool contact =
        config_.object_equilibrium && (mode_ == Mode::kBimanual || has_wrench_target_[h]);
    if (!contact) {
      lb.segment<kContactRows>(ic).setConstant(-kInf);
      ub.segment<kContactRows>(ic).setConstant(kInf);
      continue;
    }
    C.block<kContactRows, 6>(ic, kLambdaL + 6 * h) = contact_A_;
    const ContactRowVector v = contact_A_ * lambda_[h];
    ContactRowVector lo = contact_lo_ - v, hi = contact_hi_ - v;
    if (soft_) widenSoftContact(h, lo, hi);
    lb.segment<kContactRows>(ic) = lo;
    ub.segment<kContactRows>(ic) = hi;
  }
}

// ---- one control cycle of SQP iterations ------------------------------------------------------

const char* toString(SqpStop stop) noexcept {
  switch (stop) {
    case SqpStop::kConverged:
      return "converged";
    case SqpStop::kIterationCap:
      return "iteration cap";
    case SqpStop::kTimeBudget:
      return "time budget";
    case SqpStop::kFailed:
      return "QP failed";
    case SqpStop::kSoftFallback:
      return "soft fallback";
  }
  return "unknown";
}

bool Seiko::iterate() {
  const std::int64_t t0 = hal::monotonicNs();
  buildQp();
  if (observer_ != nullptr) observer_(observer_user_, qp_);
  const std::int64_t t1 = hal::monotonicNs();
  const qp::Status status =
      config_.warm_start ? solver_.solveWarm(qp_, dx_) : solver_.solve(qp_, dx_);
  const std::int64_t t2 = hal::monotonicNs();
  out_.qp_status = status;
  out_.qp_iterations += solver_.iterations();
  ++out_.sqp_iterations;
  const bool ok = status == qp::Status::kOptimal && dx_.allFinite();
  if (ok) {
    q_ += dx_.head<kJoints>();
    lambda_[kLeft] += dx_.segment<6>(kLambdaL);
    lambda_[kRight] += dx_.segment<6>(kLambdaR);
    linearise();
    if (config_.equilibrium_projection && config_.object_equilibrium && mode_ == Mode::kBimanual) {
      projectOntoEquilibrium();
    }
    out_.last_step_q = dx_.head<kJoints>().cwiseAbs().maxCoeff();
    out_.last_step_lambda = dx_.tail<12>().cwiseAbs().maxCoeff();
    out_.active_constraints = solver_.numActive();
    out_.active_inequalities = solver_.numActiveInequalities();
  }
  out_.build_ns += t1 - t0;
  out_.solve_ns += t2 - t1;
  out_.linearise_ns += hal::monotonicNs() - t2;
  return ok;
}

bool Seiko::softFallbackApplies() const {
  return config_.soft_fallback && mode_ == Mode::kBimanual && config_.object_equilibrium;
}

// The grasp check at the held state, within the actuators' limits, says by how much each family
// of rows must give; the QP is then solved once with those rows widened (the diagnosis is the
// check's verdict). Where even the actuators cannot hold the object, the diagnosis is the
// unbounded check's (which limit, by how much) and the cycle fails.
bool Seiko::iterateSoft() {
  out_.diagnosis = checkGrasp(true);
  if (out_.diagnosis.limit == GraspLimit::kUnsolved) {
    out_.diagnosis = checkGrasp(false);
    return false;
  }
  soft_ = true;
  solver_.resetWarmStart();
  out_.soft = iterate();
  soft_ = false;
  solver_.resetWarmStart();
  return out_.soft;
}

const SeikoOutput& Seiko::step() {
  const std::int64_t start = hal::monotonicNs();
  const SqpBudget& budget = config_.sqp;
  const auto budget_ns = static_cast<std::int64_t>(budget.time_budget * 1e9);
  const Vector26 x_start = stateVector();
  q_cycle_ = q_;
  out_.qp_iterations = 0;
  out_.sqp_iterations = 0;
  out_.build_ns = out_.solve_ns = out_.linearise_ns = 0;
  out_.soft = false;
  bool moved = false, soft_tried = false;
  SqpStop stop = SqpStop::kIterationCap;
  for (;;) {
    if (!iterate()) {
      soft_tried = !moved && softFallbackApplies();
      if (soft_tried) moved = iterateSoft();
      stop = out_.soft ? SqpStop::kSoftFallback : SqpStop::kFailed;
      break;
    }
    moved = true;
    if (out_.last_step_q <= budget.joint_tolerance &&
        out_.last_step_lambda <= budget.wrench_tolerance) {
      stop = SqpStop::kConverged;
      break;
    }
    if (out_.sqp_iterations >= budget.max_iterations) break;
    if (budget_ns > 0 && hal::monotonicNs() - start >= budget_ns) {
      stop = SqpStop::kTimeBudget;
      break;
    }
  }
  finishCycle(moved, stop, x_start, soft_tried);
  return out_;
}

void Seiko::finishCycle(bool moved, SqpStop stop, const Vector26& x_start, bool diagnosed) {
  out_.sqp_stop = stop;
  out_.success = moved;
  out_.consecutive_soft = out_.soft ? out_.consecutive_soft + 1 : 0;
  if (moved) {
    out_.consecutive_failures = 0;
    if (!out_.soft) out_.diagnosis = GraspVerdict{};
    const Vector26 dx = stateVector() - x_start;
    out_.step_norm = dx.cwiseAbs().maxCoeff();
    out_.step_norm_q = dx.head<kJoints>().cwiseAbs().maxCoeff();
  } else {
    dx_.setZero();  // hold the last state: never a jump
    ++out_.consecutive_failures;
    if (mode_ == Mode::kBimanual && out_.consecutive_failures == 1 && !diagnosed) {
      out_.diagnosis = checkGrasp();
    }
    out_.last_step_q = out_.last_step_lambda = 0.0;
    out_.step_norm = 0.0;
    out_.step_norm_q = 0.0;
    out_.active_constraints = 0;
    out_.active_inequalities = 0;
  }
  out_.equilibrium_residual = equilibriumResidual().cwiseAbs().maxCoeff();
  out_.closure_error = closureError().cwiseAbs().maxCoeff();
  out_.X_W_O = objectPose();
  out_.X_W_L = arm_[kLeft].X_W_hand;
  out_.X_W_R = arm_[kRight].X_W_hand;
  out_.lambda_L = lambda_[kLeft];
  out_.lambda_R = lambda_[kRight];
  out_.tau_L = arm_[kLeft].tau;
  out_.tau_R = arm_[kRight].tau;
}

}  // namespace bimanual::seiko
