// Validation of SEIKO's configuration: static messages only, no allocation.
#include "bimanual/control/seiko/seiko_config.hpp"

#include <cmath>

#include "bimanual/control/math/lie.hpp"

namespace bimanual::seiko {
namespace {

bool finitePositive(double v) { return std::isfinite(v) && v > 0.0; }
bool finiteNonNegative(double v) { return std::isfinite(v) && v >= 0.0; }

Status invalid(const char* reason) { return Status{StatusCode::kInvalidValue, reason}; }

}  // namespace

Status validate(const ObjectModel& o) noexcept {
  if (!finiteNonNegative(o.mass)) return invalid("ObjectModel.mass must be finite and >= 0 kg");
  if (!finitePositive(o.contact.mu)) {
    return invalid("ObjectModel.contact.mu must be finite and > 0");
  }
  if (!finitePositive(o.contact.half_x)) {
    return invalid("ObjectModel.contact.half_x must be finite and > 0 m");
  }
  if (!finitePositive(o.contact.half_y)) {
    return invalid("ObjectModel.contact.half_y must be finite and > 0 m");
  }
  if (!finiteNonNegative(o.contact.f_min)) {
    return invalid("ObjectModel.contact.f_min must be finite and >= 0 N");
  }
  if (std::isnan(o.contact.f_max) || !(o.contact.f_max > o.contact.f_min)) {
    return invalid("ObjectModel.contact.f_max must be > f_min");
  }
  if (!(o.contact.friction_margin >= 0.0 && o.contact.friction_margin < 0.9)) {
    return invalid("ObjectModel.contact.friction_margin must be in [0, 0.9)");
  }
  if (!(o.contact.cop_margin >= 0.0 && o.contact.cop_margin < 0.9)) {
    return invalid("ObjectModel.contact.cop_margin must be in [0, 0.9)");
  }
  return Status::Ok();
}

Status validate(const SeikoConfig& c) noexcept {
  if (!finitePositive(c.dt)) return invalid("SeikoConfig.dt must be finite and > 0 s");
  if (c.sqp.max_iterations < 1 || c.sqp.max_iterations > kMaxSqpIterations) {
    return invalid("SeikoConfig.sqp.max_iterations must be in [1, 32]");
  }
  if (!finiteNonNegative(c.sqp.time_budget)) {
    return invalid("SeikoConfig.sqp.time_budget must be finite and >= 0 s (0: no time cap)");
  }
  if (!finiteNonNegative(c.sqp.joint_tolerance)) {
    return invalid("SeikoConfig.sqp.joint_tolerance must be finite and >= 0 rad");
  }
  if (!finiteNonNegative(c.sqp.wrench_tolerance)) {
    return invalid("SeikoConfig.sqp.wrench_tolerance must be finite and >= 0 N");
  }
  const SeikoWeights& w = c.weights;
  // The two regularisations keep H positive definite: they must be strictly positive.
  if (!finitePositive(w.dq_regularisation_rate)) {
    return invalid("SeikoConfig.weights.dq_regularisation_rate must be finite and > 0");
  }
  if (!finitePositive(w.dlambda_regularisation)) {
    return invalid("SeikoConfig.weights.dlambda_regularisation must be finite and > 0");
  }
  if (!finiteNonNegative(w.posture)) {
    return invalid("SeikoConfig.weights.posture must be finite and >= 0");
  }
  if (!finiteNonNegative(w.hand_orientation)) {
    return invalid("SeikoConfig.weights.hand_orientation must be finite and >= 0");
  }
  if (!finiteNonNegative(w.hand_position)) {
    return invalid("SeikoConfig.weights.hand_position must be finite and >= 0");
  }
  if (!finiteNonNegative(w.torque)) {
    return invalid("SeikoConfig.weights.torque must be finite and >= 0");
  }
  if (!finiteNonNegative(w.wrench_target)) {
    return invalid("SeikoConfig.weights.wrench_target must be finite and >= 0");
  }
  if (!finiteNonNegative(w.torque_excess)) {
    return invalid("SeikoConfig.weights.torque_excess must be finite and >= 0");
  }
  if (!finiteNonNegative(w.contact_excess)) {
    return invalid("SeikoConfig.weights.contact_excess must be finite and >= 0");
  }
  if (!(c.torque_margin >= 0.0 && c.torque_margin < 0.5)) {
    return invalid("SeikoConfig.torque_margin must be in [0, 0.5)");
  }
  if (!finitePositive(c.posture_error_clamp)) {
    return invalid("SeikoConfig.posture_error_clamp must be > 0");
  }
  if (!finitePositive(c.orientation_error_clamp)) {
    return invalid("SeikoConfig.orientation_error_clamp must be > 0");
  }
  if (!finitePositive(c.position_error_clamp)) {
    return invalid("SeikoConfig.position_error_clamp must be > 0");
  }
  if (!finitePositive(c.closure_error_clamp)) {
    return invalid("SeikoConfig.closure_error_clamp must be > 0");
  }
  for (int i = 0; i < kJoints; ++i) {
    const double r = c.torque_limit_ratio(i);
    if (!(std::isfinite(r) && r > 0.0 && r <= 1.0)) {
      return invalid("SeikoConfig.torque_limit_ratio entries must be in (0, 1]");
    }
  }
  if (!finiteNonNegative(c.active_tolerance)) {
    return invalid("SeikoConfig.active_tolerance must be >= 0");
  }
  return validate(c.object);
}

Status validate(const GraspGeometry& g) noexcept {
  if (!g.p_L_com.allFinite()) return invalid("GraspGeometry.p_L_com has a non-finite entry");
  if (!g.X_L_R.p.allFinite()) return invalid("GraspGeometry.X_L_R.p has a non-finite entry");
  if (!lie::isRotation(g.X_L_R.R)) return invalid("GraspGeometry.X_L_R.R is not a rotation matrix");
  return Status::Ok();
}

}  // namespace bimanual::seiko
