// Validation of SEIKO's configuration: static messages only, no allocation.
#include "bimanual/control/seiko/seiko_config.hpp"

#include <cmath>

#include "bimanual/control/math/lie.hpp"

namespace bimanual::seiko {
namespace {

bool finitePositive(double v) { return std::isfinite(v) && v > 0.0; }
bool finiteNonNegative(double v) { return std::isfinite(v) && v >= 0.0; }

}  // namespace

const char* validate(const ObjectModel& o) {
  if (!finiteNonNegative(o.mass)) return "ObjectModel.mass must be finite and >= 0 kg";
  if (!finitePositive(o.contact.mu)) return "ObjectModel.contact.mu must be finite and > 0";
  if (!finitePositive(o.contact.half_x))
    return "ObjectModel.contact.half_x must be finite and > 0 m";
  if (!finitePositive(o.contact.half_y))
    return "ObjectModel.contact.half_y must be finite and > 0 m";
  if (!finiteNonNegative(o.contact.f_min))
    return "ObjectModel.contact.f_min must be finite and >= 0 N";
  if (std::isnan(o.contact.f_max) || !(o.contact.f_max > o.contact.f_min)) {
    return "ObjectModel.contact.f_max must be > f_min";
  }
  return nullptr;
}

const char* validate(const SeikoConfig& c) {
  if (!finitePositive(c.dt)) return "SeikoConfig.dt must be finite and > 0 s";
  const SeikoWeights& w = c.weights;
  // The two regularisations keep H positive definite: they must be strictly positive.
  if (!finitePositive(w.dq_regularisation_rate)) {
    return "SeikoConfig.weights.dq_regularisation_rate must be finite and > 0";
  }
  if (!finitePositive(w.dlambda_regularisation)) {
    return "SeikoConfig.weights.dlambda_regularisation must be finite and > 0";
  }
  if (!finiteNonNegative(w.posture)) return "SeikoConfig.weights.posture must be finite and >= 0";
  if (!finiteNonNegative(w.hand_orientation)) {
    return "SeikoConfig.weights.hand_orientation must be finite and >= 0";
  }
  if (!finiteNonNegative(w.hand_position)) {
    return "SeikoConfig.weights.hand_position must be finite and >= 0";
  }
  if (!finiteNonNegative(w.torque)) return "SeikoConfig.weights.torque must be finite and >= 0";
  if (!finiteNonNegative(w.wrench_target)) {
    return "SeikoConfig.weights.wrench_target must be finite and >= 0";
  }
  if (!finitePositive(c.posture_error_clamp)) return "SeikoConfig.posture_error_clamp must be > 0";
  if (!finitePositive(c.orientation_error_clamp)) {
    return "SeikoConfig.orientation_error_clamp must be > 0";
  }
  if (!finitePositive(c.position_error_clamp))
    return "SeikoConfig.position_error_clamp must be > 0";
  if (!finitePositive(c.closure_error_clamp)) return "SeikoConfig.closure_error_clamp must be > 0";
  for (int i = 0; i < kJoints; ++i) {
    const double r = c.torque_limit_ratio(i);
    if (!(std::isfinite(r) && r > 0.0 && r <= 1.0)) {
      return "SeikoConfig.torque_limit_ratio entries must be in (0, 1]";
    }
  }
  if (!finiteNonNegative(c.active_tolerance)) return "SeikoConfig.active_tolerance must be >= 0";
  return validate(c.object);
}

const char* validate(const GraspGeometry& g) {
  if (!g.p_L_com.allFinite()) return "GraspGeometry.p_L_com has a non-finite entry";
  if (!g.X_L_R.p.allFinite()) return "GraspGeometry.X_L_R.p has a non-finite entry";
  if (!lie::isRotation(g.X_L_R.R)) return "GraspGeometry.X_L_R.R is not a rotation matrix";
  return nullptr;
}

}  // namespace bimanual::seiko
