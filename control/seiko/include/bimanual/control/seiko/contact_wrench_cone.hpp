// Contact wrench cone of a rectangular surface contact (Caron, Pham, Nakamura, ICRA 2015) as 17
// double-sided linear rows lo <= A w <= hi on the wrench w = [tau; f] the hand applies ON THE
// OBJECT, in the hand frame (origin at the pad centre, z into the object; f_z > 0 compresses).
// Rows: 0 normal force f_min..f_max, 1-4 friction pyramid (mu), 5-8 centre of pressure within the
// pad |x| <= X, |y| <= Y, 9-16 torsion (tau_min <= tau_z <= tau_max): the paper's 18 one-sided
// rows, with mu, X and Y reduced by the configured margins. Header-only, allocation-free.
// derivation: docs/seiko.md ("The contact wrench cone of a rectangular pad": every row, the closed
// form and how it was checked).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <limits>

namespace bimanual::seiko {

inline constexpr int kContactRows = 17;          // double-sided rows per contact
inline constexpr int kContactOneSidedRows = 18;  // the same rows counted one-sided (paper)

struct ContactParams {
  double mu = 0.4;       // friction coefficient (pyramid), -
  double half_x = 0.05;  // pad half-size X along the hand frame x axis, m
  double half_y = 0.05;  // pad half-size Y along the hand frame y axis, m
  double f_min = 5.0;    // minimum normal (compressive) force, N: a pad never planned unloaded
  double f_max = 150.0;  // maximum normal force, N: what an arm's pad squeeze can deliver
  // Reserves the rows keep, as fractions: the friction and torsion rows use
  // mu (1 - friction_margin), the centre-of-pressure and torsion rows the pad's half sizes times
  // (1 - cop_margin). The plan minimises torque, which puts the wrenches on the rows' edges; these
  // keep them inside. Off by default: the scenarios plan with a lower friction than the true one
  // (planning_mu), and 10 % of each makes the off-centre rotation of seiko_experiments_test
  // infeasible from its first step (docs/seiko.md).
  double friction_margin = 0.0;
  double cop_margin = 0.0;
};

using ContactRowMatrix = Eigen::Matrix<double, kContactRows, 6>;
using ContactRowVector = Eigen::Matrix<double, kContactRows, 1>;

// Fills the rows lo <= A w <= hi (docs/seiko.md; lo = -inf except row 0).
inline void contactWrenchConeRows(const ContactParams& c, ContactRowMatrix& A, ContactRowVector& lo,
                                  ContactRowVector& hi) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  enum { tx = 0, ty = 1, tz = 2, fx = 3, fy = 4, fz = 5 };
  const double mu = c.mu * (1.0 - c.friction_margin);
  const double X = c.half_x * (1.0 - c.cop_margin), Y = c.half_y * (1.0 - c.cop_margin);
  A.setZero();
  lo.setConstant(-kInf);
  hi.setZero();
  A(0, fz) = 1.0;
  lo(0) = c.f_min;
  hi(0) = c.f_max;
  int r = 1;
  for (int axis : {fx, fy}) {
    for (double s : {1.0, -1.0}) {
      A(r, axis) = s;
      A(r, fz) = -mu;
      ++r;
    }
  }
  for (double s : {1.0, -1.0}) {
    A(r, tx) = s;
    A(r, fz) = -Y;
    ++r;
  }
  for (double s : {1.0, -1.0}) {
    A(r, ty) = s;
    A(r, fz) = -X;
    ++r;
  }
  for (double sz : {1.0, -1.0}) {  // +1: the tau_max rows, -1: the tau_min rows
    for (double s1 : {1.0, -1.0}) {
      for (double s2 : {1.0, -1.0}) {
        A(r, tz) = sz;
        A(r, fx) = s1 * Y;
        A(r, tx) = s1 * sz * mu;
        A(r, fy) = s2 * X;
        A(r, ty) = s2 * sz * mu;
        A(r, fz) = -mu * (X + Y);
        ++r;
      }
    }
  }
}

// Smallest slack of the rows at wrench w (>= 0: inside the cone); `row` gets the most violated row.
inline double contactWrenchConeMargin(const ContactParams& c, const Eigen::Matrix<double, 6, 1>& w,
                                      int* row = nullptr) {
  ContactRowMatrix A;
  ContactRowVector lo, hi;
  contactWrenchConeRows(c, A, lo, hi);
  const ContactRowVector v = A * w;
  double margin = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kContactRows; ++i) {
    const double slack = std::min(v(i) - lo(i), hi(i) - v(i));
    if (slack < margin) {
      margin = slack;
      if (row != nullptr) *row = i;
    }
  }
  return margin;
}

}  // namespace bimanual::seiko
