// Admittance of eqs. 9-10; docs/admittance.md has the readings of the printed equations.
#include "bimanual/control/admittance/admittance.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace bimanual::admittance {

void Admittance::init(const AdmittanceConfig& config, const SE3& X_W_O_start) {
  const char* error = nullptr;
  if (!(config.inertia.array() > 0.0).all() || !config.inertia.allFinite()) {
    error = "admittance: inertia must be finite and > 0 in every dimension";
  } else if (!(config.stiffness.array() >= 0.0).all() || !(config.damping.array() >= 0.0).all()) {
    error = "admittance: stiffness and damping must be >= 0";
  } else if (!(config.dt > 0.0)) {
    error = "admittance: dt must be > 0";
  } else if (!(config.max_dtwist_angular > 0.0 && config.max_dtwist_linear > 0.0)) {
    error = "admittance: max_dtwist_angular and max_dtwist_linear must be > 0";
  } else if (!(config.feasibility_radius_angular > 0.0 && config.feasibility_radius_linear > 0.0 &&
               std::isfinite(config.feasibility_radius_angular) &&
               std::isfinite(config.feasibility_radius_linear))) {
    error = "admittance: feasibility_radius_angular and feasibility_radius_linear must be > 0";
  }
  if (error != nullptr) throw std::runtime_error(error);
  config_ = config;
  reset(X_W_O_start);
}

void Admittance::reset(const SE3& X_W_O, const Vector6& twist) noexcept {
  X_ = X_W_O;
  twist_ = twist;
  acc_.setZero();
}

const SE3& Admittance::step(const AdmittanceInput& in) {
  const double dt = config_.dt;
  Vector6 lambda_d = in.lambda_adm_d;
  if (config_.spring_damper) {
    lambda_d = -config_.stiffness.cwiseProduct(lie::poseError(in.X_W_O_desired, X_)) +
               config_.damping.cwiseProduct(twist_);
  }
  acc_ = (in.lambda_ext_OW - lambda_d).cwiseQuotient(config_.inertia);
  if (!acc_.allFinite()) acc_.setZero();  // a NaN wrench must not poison the target

  bool bounded = false;
  for (int i = 0; i < 6; ++i) {
    const double bound = i < 3 ? config_.max_dtwist_angular : config_.max_dtwist_linear;
    const double change = acc_[i] * dt;
    if (std::abs(change) > bound) bounded = true;
    twist_[i] += std::copysign(std::min(std::abs(change), bound), change);
  }
  if (bounded) ++bounded_cycles_;
  if (config_.bound_by_feasibility && holdOnSphere(in.X_W_O_adapted)) ++sphere_cycles_;
  X_ = lie::applyIncrement(X_, twist_ * dt);
  return X_;
}

// The target's lead over the adapted pose, d = X (-) X_adapted (rotation and position, W axes,
// like the twist). Where |d| >= radius, the twist's component along d is removed: the target
// stays on the sphere (it may slide along it, or come back), so a push against a limit SEIKO
// holds does not wind the target up. Returns whether it bound.
bool Admittance::holdOnSphere(const SE3& X_W_O_adapted) noexcept {
  const Vector6 lead = lie::poseError(X_, X_W_O_adapted);
  if (!lead.allFinite()) return false;
  bool held = false;
  for (int part = 0; part < 2; ++part) {
    const Vector3 d = lead.segment<3>(3 * part);
    const double radius =
        part == 0 ? config_.feasibility_radius_angular : config_.feasibility_radius_linear;
    const double n = d.norm();
    if (n < radius) continue;
    const Vector3 u = d / n;
    const double outward = u.dot(twist_.segment<3>(3 * part));
    if (outward <= 0.0) continue;
    twist_.segment<3>(3 * part) -= outward * u;
    held = true;
  }
  return held;
}

}  // namespace bimanual::admittance
