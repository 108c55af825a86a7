#include "bimanual/control/seiko/grasp_check.hpp"

#include <limits>

#include "bimanual/hal/text.hpp"

namespace bimanual::seiko {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kPadSlack0 = 12;                                          // pad h family f: + 4h + f
constexpr int kJointSlack0 = kPadSlack0 + 2 * GraspChecker::kFamilies;  // arm h joint j: + 7h + j
constexpr double kLambdaWeight = 1e-6;  // keeps H positive definite; far below a slack's cost
constexpr double kSlackWeight = 1e-3;   // quadratic, beside the linear cost of 1 per N or N*m

const char* unitOf(GraspLimit limit) {
  return limit == GraspLimit::kNormalForce || limit == GraspLimit::kFriction ? "N" : "N*m";
}

// " over by 0.31", or " over by less than 0.01" where two decimals would read 0.00.
hal::TextWriter& overBy(hal::TextWriter& t, double excess) {
  return excess < 0.005 ? t.add(" over by less than 0.01") : t.add(" over by ").fixed2(excess);
}

}  // namespace

const char* toString(GraspLimit limit) noexcept {
  switch (limit) {
    case GraspLimit::kNone:
      return "none";
    case GraspLimit::kNormalForce:
      return "normal force";
    case GraspLimit::kFriction:
      return "friction";
    case GraspLimit::kCentreOfPressure:
      return "centre of pressure";
    case GraspLimit::kTorsion:
      return "torsion";
    case GraspLimit::kJointTorque:
      return "torque";
    case GraspLimit::kUnsolved:
      return "unsolved";
  }
  return "unknown";
}

std::size_t describe(const GraspVerdict& v, char* out, std::size_t n) noexcept {
  if (n == 0) return 0;
  hal::TextWriter t(out, n);
  const char* hand = v.hand == 0 ? "left" : "right";
  if (v.limit == GraspLimit::kNone) {
    t.add("holdable");
  } else if (v.limit == GraspLimit::kUnsolved) {
    t.add("grasp check unsolved (").add(qp::toString(v.qp_status)).add(")");
  } else if (v.limit == GraspLimit::kJointTorque) {
    t.add(hand).add(" joint ").add(static_cast<unsigned>(v.joint + 1)).add(" torque");
    overBy(t, v.excess).add(" N*m");
  } else {
    t.add(hand).add(" pad ").add(toString(v.limit));
    overBy(t, v.excess).add(" ").add(unitOf(v.limit));
  }
  if (v.others > 0) t.add(" (and ").add(static_cast<unsigned>(v.others)).add(" more)");
  return t.size();
}

void GraspChecker::build(const GraspProblem& p) noexcept {
  qp_.H.setZero();
  qp_.H.diagonal().head<12>().setConstant(kLambdaWeight);
  qp_.H.diagonal().tail<kSlacks>().setConstant(kSlackWeight);
  qp_.g.setZero();
  qp_.g.tail<kSlacks>().setOnes();
  qp_.A_eq.setZero();
  qp_.A_eq.leftCols<12>() = p.A_lambda;
  qp_.b_eq = -p.b;
  qp_.C.setZero();
  qp_.lb.setConstant(-kInf);
  qp_.ub.setConstant(kInf);

  ContactRowMatrix A;
  ContactRowVector lo, hi;
  contactWrenchConeRows(p.contact, A, lo, hi);
  int row = 0;
  for (int h = 0; h < 2; ++h) {
    const int pad = kPadSlack0 + kFamilies * h;
    // The normal force is bounded both ways: one widened row per side.
    qp_.C.block<1, 6>(row, 6 * h) = A.row(0);
    qp_.C(row, pad) = 1.0;
    qp_.lb(row++) = lo(0);
    qp_.C.block<1, 6>(row, 6 * h) = A.row(0);
    qp_.C(row, pad) = -1.0;
    qp_.ub(row++) = hi(0);
    for (int r = 1; r < kContactRows; ++r) {  // one-sided: A_r w <= hi_r
      qp_.C.block<1, 6>(row, 6 * h) = A.row(r);
      qp_.C(row, pad + contactFamilyOf(r)) = -1.0;
      qp_.ub(row++) = hi(r);
    }
  }
  for (int h = 0; h < 2; ++h) {
    for (int j = 0; j < hal::kArmJoints; ++j) {
      const int s = kJointSlack0 + hal::kArmJoints * h + j;
      const double L = p.limit[h](j), t0 = p.tau0[h](j);
      qp_.C.block<1, 6>(row, 6 * h) = p.J_local[h].col(j).transpose();
      qp_.C(row, s) = 1.0;
      qp_.lb(row++) = -L - t0;
      qp_.C.block<1, 6>(row, 6 * h) = p.J_local[h].col(j).transpose();
      qp_.C(row, s) = -1.0;
      qp_.ub(row++) = L - t0;
    }
  }
  for (int s = 0; s < kSlacks; ++s) {
    qp_.C(row, 12 + s) = 1.0;
    qp_.lb(row) = 0.0;
    if (12 + s >= kJointSlack0) {
      const int k = 12 + s - kJointSlack0;
      qp_.ub(row) = p.slack_cap[k / hal::kArmJoints](k % hal::kArmJoints);
    }
    ++row;
  }
}

GraspVerdict GraspChecker::verdict() const noexcept {
  GraspVerdict v;
  int worst = -1, over = 0;
  for (int s = 0; s < kSlacks; ++s) {
    if (slack_(s) <= kTolerance) continue;
    ++over;
    if (worst < 0 || slack_(s) > slack_(worst)) worst = s;
  }
  if (worst < 0) return v;
  v.excess = slack_(worst);
  v.others = static_cast<std::uint8_t>(over - 1);
  const int k = worst + 12;
  if (k < kJointSlack0) {
    v.hand = static_cast<std::int8_t>((k - kPadSlack0) / kFamilies);
    v.limit = static_cast<GraspLimit>(1 + (k - kPadSlack0) % kFamilies);
  } else {
    v.hand = static_cast<std::int8_t>((k - kJointSlack0) / hal::kArmJoints);
    v.joint = static_cast<std::int8_t>((k - kJointSlack0) % hal::kArmJoints);
    v.limit = GraspLimit::kJointTorque;
  }
  return v;
}

GraspVerdict GraspChecker::check(const GraspProblem& p) noexcept {
  build(p);
  Solver::Vector x;
  const qp::Status status = solver_.solve(qp_, x);
  if (!qp::ok(status)) {
    GraspVerdict v;
    v.limit = GraspLimit::kUnsolved;
    v.qp_status = status;
    return v;
  }
  lambda_ = x.head<12>();
  slack_ = x.tail<kSlacks>();
  return verdict();
}

}  // namespace bimanual::seiko
