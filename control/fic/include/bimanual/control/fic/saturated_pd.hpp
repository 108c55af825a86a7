// Saturated PD, one dimension (paper eq. 12), and its 6-D and joint-space stacks.
//
//   PD(err, vel) = F_k(err) - k_d vel,   F_k = k_p err if |err| < d, else sign(err) f,
// with err = alpha_d - alpha (desired minus measured) and vel = d alpha / dt (the measured rate, as
// printed: no desired-velocity feed-forward). k_p d = f, so F_k is continuous at |err| = d.
// The spring is conservative with potential V(err) = k_p err^2 / 2 inside, f |err| - f d / 2
// beyond; with k_d >= 0 the law is passive.
#pragma once

#include <cmath>

#include "bimanual/control/fic/fic_params.hpp"
#include "bimanual/control/math/spatial.hpp"

namespace bimanual::fic {

// Precomputed gains of one dimension (no sqrt in the loop).
struct SaturatedPd {
  double kp = 0.0, kd = 0.0, f = 0.0, d = 1.0;

  SaturatedPd() = default;
  explicit SaturatedPd(const SaturationParams& p) : kp(p.kp()), kd(p.kd()), f(p.f), d(p.d) {}

  double spring(double err) const { return std::abs(err) < d ? kp * err : std::copysign(f, err); }
  double force(double err, double vel) const { return spring(err) - kd * vel; }
  double potential(double err) const {
    const double a = std::abs(err);
    return a < d ? 0.5 * kp * a * a : f * a - 0.5 * f * d;
  }
};

// Six decoupled saturated PDs, [angular; linear].
struct SaturatedPd6 {
  SaturatedPd dim[6];

  SaturatedPd6() = default;
  explicit SaturatedPd6(const CartesianGains& g) {
    for (int i = 0; i < 6; ++i) dim[i] = SaturatedPd(g.dim(i));
  }
  Vector6 force(const Vector6& err, const Vector6& vel) const {
    Vector6 out;
    for (int i = 0; i < 6; ++i) out[i] = dim[i].force(err[i], vel[i]);
    return out;
  }
  double potential(const Vector6& err) const {
    double v = 0.0;
    for (int i = 0; i < 6; ++i) v += dim[i].potential(err[i]);
    return v;
  }
};

}  // namespace bimanual::fic
