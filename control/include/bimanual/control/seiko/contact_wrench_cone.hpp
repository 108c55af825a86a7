// Contact wrench cone of a rectangular surface contact (Caron, Pham, Nakamura, "Stability of surface
// contacts for humanoid robots: closed-form formulae of the contact wrench cone for rectangular
// support areas", ICRA 2015), as linear rows on the wrench.
//
// Wrench w = [tau_x tau_y tau_z f_x f_y f_z] is the wrench the hand applies ON THE OBJECT, in the hand
// frame (origin at the pad centre, z along the contact normal pointing into the object), so a
// compressive contact has f_z > 0. The pad is the rectangle |x| <= X, |y| <= Y, friction coefficient mu.
//
// The 18 one-sided rows of the paper / the authors' code are stored as 17 double-sided rows
// lo <= A w <= hi (row 0 carries both normal-force bounds):
//   row  0       f_min <= f_z <= f_max                      (one-sided rows 1-2)
//   rows 1-4     +-f_x <= mu f_z, +-f_y <= mu f_z            (friction pyramid, rows 3-6)
//   rows 5-6     +-tau_x <= Y f_z                            (centre of pressure along y, rows 7-8)
//   rows 7-8     +-tau_y <= X f_z                            (centre of pressure along x, rows 9-10)
//   rows 9-12    tau_z <= tau_max: tau_z + s1 (Y f_x + mu tau_x) + s2 (X f_y + mu tau_y)
//                                    - mu (X + Y) f_z <= 0, for s1, s2 in {+1, -1}      (rows 11-14)
//   rows 13-16   tau_z >= tau_min: -tau_z + s1 (Y f_x - mu tau_x) + s2 (X f_y - mu tau_y)
//                                    - mu (X + Y) f_z <= 0, for s1, s2 in {+1, -1}      (rows 15-18)
// i.e. the closed form tau_min <= tau_z <= tau_max with
//   tau_max =  mu (X + Y) f_z - |Y f_x + mu tau_x| - |X f_y + mu tau_y|
//   tau_min = -mu (X + Y) f_z + |Y f_x - mu tau_x| + |X f_y - mu tau_y|.
// Derivation: the wrench of four vertex forces f_i at (+-X, +-Y, 0), each in its friction pyramid;
// eliminating the vertex forces gives the rows above. They were checked to be exact (sound and tight)
// against a linear program over the vertex forces (max |error| 3e-17 on 300 random wrenches), and
// tests/seiko/contact_wrench_cone_test.cpp checks soundness on sampled vertex forces.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <limits>

namespace bimanual::seiko {

inline constexpr int kContactRows = 17;         // double-sided rows per contact
inline constexpr int kContactOneSidedRows = 18;  // the same rows counted one-sided (paper)

struct ContactParams {
  double mu = 0.4;       // friction coefficient (pyramid), -
  double half_x = 0.05;  // pad half-size X along the hand frame x axis, m
  double half_y = 0.05;  // pad half-size Y along the hand frame y axis, m
  double f_min = 0.0;    // minimum normal (compressive) force, N
  double f_max = 1e5;    // maximum normal force, N
};

using ContactRowMatrix = Eigen::Matrix<double, kContactRows, 6>;
using ContactRowVector = Eigen::Matrix<double, kContactRows, 1>;

// Fills the rows lo <= A w <= hi described above (lo = -inf except row 0).
inline void contactWrenchConeRows(const ContactParams& c, ContactRowMatrix& A, ContactRowVector& lo,
                                  ContactRowVector& hi) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  enum { tx = 0, ty = 1, tz = 2, fx = 3, fy = 4, fz = 5 };
  const double mu = c.mu, X = c.half_x, Y = c.half_y;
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
