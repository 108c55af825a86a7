// Physical consistency of a rigid body's rotational inertia: positive principal moments that
// satisfy the triangle inequality (the sum of any two is at least the third). The derivation of
// the nearest consistent inertia is in docs/robots.md.
#pragma once

#include <Eigen/Eigenvalues>

#include "bimanual/control/math/spatial.hpp"

namespace bimanual::model {

// Principal moments in ascending order (kg m^2).
inline Vector3 principalMoments(const Matrix3& I) {
  return Eigen::SelfAdjointEigenSolver<Matrix3>(I, Eigen::EigenvaluesOnly).eigenvalues();
}

// m (ascending) satisfies m0 + m1 >= m2, up to a relative rounding tolerance.
inline bool satisfiesTriangleInequality(const Vector3& m) {
  return m(0) + m(1) >= m(2) * (1.0 - 1e-9);
}

// The rotational inertia nearest to I (Frobenius norm) whose principal moments satisfy the
// triangle inequality: same principal axes, the moments projected onto m0 + m1 >= m2, which moves
// each by a third of the violation d = m2 - m0 - m1 (m0 and m1 up, m2 down). I itself if it is
// consistent already. Init-time (eigen decomposition).
inline Matrix3 nearestConsistentInertia(const Matrix3& I) {
  const Eigen::SelfAdjointEigenSolver<Matrix3> eig(I);
  Vector3 m = eig.eigenvalues();
  const double d = m(2) - m(0) - m(1);
  if (d <= 0.0) return I;
  m += (d / 3.0) * Vector3(1.0, 1.0, -1.0);
  const Matrix3& V = eig.eigenvectors();
  return V * m.asDiagonal() * V.transpose();
}

}  // namespace bimanual::model
