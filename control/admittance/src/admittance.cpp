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

  double bound_ang = config_.max_dtwist_angular, bound_lin = config_.max_dtwist_linear;
  if (config_.bound_by_feasibility) {
    const Vector6 gap = lie::poseError(in.X_W_O_adapted, in.X_W_O_desired);
    if (gap.allFinite()) {
      bound_ang = std::min(bound_ang, gap.head<3>().norm() / dt);
      bound_lin = std::min(bound_lin, gap.tail<3>().norm() / dt);
    }
  }
  bool bounded = false;
  for (int i = 0; i < 6; ++i) {
    const double bound = i < 3 ? bound_ang : bound_lin;
    const double change = acc_[i] * dt;
    if (std::abs(change) > bound) bounded = true;
    twist_[i] += std::copysign(std::min(std::abs(change), bound), change);
  }
  if (bounded) ++bounded_cycles_;
  X_ = lie::applyIncrement(X_, twist_ * dt);
  return X_;
}

}  // namespace bimanual::admittance
