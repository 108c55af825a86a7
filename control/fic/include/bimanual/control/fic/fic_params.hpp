// Parameters of the interaction controller's saturated laws (paper Table I) and their checks.
//
// Each mono-dimensional law (eq. 12 PD, eq. 13 NLPD) is tuned by three numbers:
//   f    : saturation force (N, or N*m for angular and joint dimensions),
//   d    : error at which the force saturates (m, or rad),
//   zeta : damping factor; k_p = f / d and k_d = 2 zeta sqrt(k_p), exactly as the paper prints it
//          (for a unit mass zeta is the damping ratio; for a heavier mass the ratio is
//          zeta/sqrt(m)).
// config/fic.yaml lists the same defaults (angles there in degrees, keys ending in _deg).
#pragma once

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace bimanual::fic {

constexpr double degToRad(double deg) { return deg * std::numbers::pi / 180.0; }

struct SaturationParams {
  double f = 1.0;     // N or N*m
  double d = 1.0;     // m or rad
  double zeta = 0.0;  // dimensionless
  double kp() const { return f / d; }
  double kd() const { return 2.0 * zeta * std::sqrt(kp()); }
};

// Gains of a 6-D Cartesian law; dimensions ordered [angular x,y,z; linear x,y,z] like every spatial
// vector of the project.
struct CartesianGains {
  SaturationParams angular;
  SaturationParams linear;
  const SaturationParams& dim(int i) const { return i < 3 ? angular : linear; }
};

// Table I of the paper. f_lin is "10-40 N" in the table; 20 N is the default used here.
// Table I prints the unit of f_rel,ang as N; it is a torque (N*m).
struct FicParams {
  CartesianGains cartesian{{2.0, degToRad(8.0), 0.2}, {20.0, 0.08, 0.8}};  // NLPD per hand
  CartesianGains relative{{5.0, degToRad(5.0), 0.1}, {50.0, 0.05, 0.4}};   // PD on X_L_R
  SaturationParams joint{0.3, degToRad(10.0), 0.0};                        // PD on q per joint
  double xi = 0.9;  // NLPD: fraction of d where the tanh saturation starts (eq. 13)
};

inline bool usable(const SaturationParams& p) {
  return std::isfinite(p.f) && p.f > 0.0 && std::isfinite(p.d) && p.d > 0.0 &&
         std::isfinite(p.zeta) && p.zeta >= 0.0;
}

// Init-time: throws std::runtime_error naming the offending field when p is not usable.
inline void validate(const FicParams& p) {
  const char* error = nullptr;
  if (!usable(p.cartesian.angular)) {
    error = "fic.cartesian.angular: f, d > 0 and zeta >= 0 required";
  } else if (!usable(p.cartesian.linear)) {
    error = "fic.cartesian.linear: f, d > 0 and zeta >= 0 required";
  } else if (!usable(p.relative.angular)) {
    error = "fic.relative.angular: f, d > 0 and zeta >= 0 required";
  } else if (!usable(p.relative.linear)) {
    error = "fic.relative.linear: f, d > 0 and zeta >= 0 required";
  } else if (!usable(p.joint)) {
    error = "fic.joint: f, d > 0 and zeta >= 0 required";
  } else if (!(p.xi > 0.0 && p.xi < 1.0)) {
    error = "fic.xi must be in (0, 1)";
  }
  if (error != nullptr) throw std::runtime_error(error);
}

}  // namespace bimanual::fic
