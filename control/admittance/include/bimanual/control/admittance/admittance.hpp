// Admittance of the object target (paper eqs. 9-10), one step() per control cycle: the external
// wrench on the object ([torque; force] about its CoM, W's axes; N*m, N) drives a mass-spring-
// damper whose pose X_W_O_target (in W) is the object target SEIKO adapts. The twist's change per
// cycle is bounded (hard caps), and the target never leads SEIKO's adapted pose by more than the
// feasibility sphere's radius (no wind-up against a limit). init() is init-time and throws;
// reset() and step() never allocate, throw or do I/O.
// derivation: docs/admittance.md (the equations as implemented, the readings of the printed ones).
#pragma once

#include <cstdint>

#include "bimanual/control/math/lie.hpp"

namespace bimanual::admittance {

struct AdmittanceConfig {
  Vector6 inertia = (Vector6() << 0.5, 0.5, 0.5, 5.0, 5.0, 5.0).finished();  // kg*m^2, kg
  Vector6 stiffness = (Vector6() << 10.0, 10.0, 10.0, 200.0, 200.0, 200.0).finished();  // K_d
  Vector6 damping = (Vector6() << 4.0, 4.0, 4.0, 60.0, 60.0, 60.0).finished();          // D_d
  bool spring_damper = true;  // false: lambda_adm_d is an input
  // The feasibility sphere (docs/admittance.md): where the target leads SEIKO's adapted pose by
  // the radius or more, the part of the twist that would take it further is removed.
  bool bound_by_feasibility = true;
  double feasibility_radius_angular = 0.1;  // rad
  double feasibility_radius_linear = 0.02;  // m
  // Hard caps on the twist change per cycle, from the Panda's Cartesian acceleration limits
  // (25 rad/s^2, 13 m/s^2) times dt.
  double max_dtwist_angular = 25.0e-3;  // rad/s per cycle
  double max_dtwist_linear = 13.0e-3;   // m/s per cycle
  double dt = 1e-3;
};

struct AdmittanceInput {
  Vector6 lambda_ext_OW = Vector6::Zero();  // external wrench on the object (estimator, lambda_OW)
  SE3 X_W_O_desired;                        // operator's object command (spring rest pose, X_d)
  Vector6 lambda_adm_d = Vector6::Zero();   // given desired wrench (spring_damper = false)
  SE3 X_W_O_adapted;                        // SEIKO's adapted object pose (the sphere's centre)
};

class Admittance {
 public:
  // Init-time: throws std::runtime_error naming the bad field.
  void init(const AdmittanceConfig& config, const SE3& X_W_O_start);
  // Real-time (mode switches): restarts at X_W_O with `twist`; cannot fail.
  void reset(const SE3& X_W_O, const Vector6& twist = Vector6::Zero()) noexcept;
  // One cycle; returns the new object target.
  const SE3& step(const AdmittanceInput& in);

  const SE3& target() const { return X_; }
  const Vector6& twist() const { return twist_; }
  const Vector6& acceleration() const { return acc_; }
  std::uint64_t boundedCycles() const { return bounded_cycles_; }  // a hard cap bound
  std::uint64_t sphereCycles() const { return sphere_cycles_; }    // held on the sphere

 private:
  bool holdOnSphere(const SE3& X_W_O_adapted) noexcept;

  AdmittanceConfig config_;
  SE3 X_;
  Vector6 twist_ = Vector6::Zero(), acc_ = Vector6::Zero();
  std::uint64_t bounded_cycles_ = 0, sphere_cycles_ = 0;
};

}  // namespace bimanual::admittance
