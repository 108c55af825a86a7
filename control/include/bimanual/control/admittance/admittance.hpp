// Admittance of the object target (paper eqs. 9-10), one step per control cycle.
//
//   Xdd = M^-1 (lambda_O_ext - lambda_adm_d)                                   (eq. 9)
//   lambda_adm_d = given, or the spring-damper  K (X - X_d) + D Xd             (eq. 10, see below)
//   Xd(t+dt) = Xd(t) + dXd,  dXd_i = sign(Xdd_i) min(|Xdd_i| dt, dXd_max)       (bounded change)
//   X(t+dt)  = X(t) (+) Xd(t+dt) dt                                            (semi-implicit)
// Readings of the printed equations (documented choices):
//  - eq. 10 prints K (X_d - X) - D Xd; inserted in eq. 9 that is a negative stiffness and damping
//    (unstable). The intent is the stable mass-spring-damper M Xdd + D Xd + K (X - X_d) =
//    lambda_ext, so lambda_adm_d = K (X - X_d) + D Xd, with X - X_d = -lie::poseError(X_d, X).
//  - the paper prints sign(Xdd) max(|Xdd| dt, dXd_max); "bounding the twist to the feasibility
//  sphere"
//    means a bound, i.e. min (the lead's reading, issue 5). dXd_max = ||X_O_target - X_O_d|| / dt
//    with X_O_target = SEIKO's adapted object target and X_O_d the desired one; it is applied
//    separately to the angular (rotation distance, rad) and linear (m) components, since one norm
//    of rad and m mixes units. CAUTION: read literally, a fully feasible command (SEIKO adapts
//    nothing, distance 0) freezes the admittance; set bound_by_feasibility = false to use only the
//    hard per-cycle caps.
//  - the position update uses the new twist (semi-implicit Euler, as in eq. 10 read with the
//  updated
//    rate); poses are on SE(3): R <- exp(omega dt) R, p <- p + v dt (twist world-aligned at the
//    CoM).
// The output X_W_O_target is the object target that SEIKO adapts.
#pragma once

#include <cstdint>

#include "bimanual/control/lie.hpp"

namespace bimanual::admittance {

struct AdmittanceConfig {
  Vector6 inertia = (Vector6() << 0.5, 0.5, 0.5, 5.0, 5.0, 5.0).finished();  // kg*m^2, kg
  Vector6 stiffness = (Vector6() << 10.0, 10.0, 10.0, 200.0, 200.0, 200.0).finished();  // K_d
  Vector6 damping = (Vector6() << 4.0, 4.0, 4.0, 60.0, 60.0, 60.0).finished();          // D_d
  bool spring_damper = true;         // false: lambda_adm_d is an input
  bool bound_by_feasibility = true;  // the eq. 10 sphere (see above)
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
  SE3 X_W_O_adapted;                        // SEIKO's adapted object target (for the sphere)
};

class Admittance {
 public:
  // nullptr or a message naming the bad field.
  const char* init(const AdmittanceConfig& config, const SE3& X_W_O_start);
  void reset(const SE3& X_W_O, const Vector6& twist = Vector6::Zero());
  // One cycle; returns the new object target.
  const SE3& step(const AdmittanceInput& in);

  const SE3& target() const { return X_; }
  const Vector6& twist() const { return twist_; }
  const Vector6& acceleration() const { return acc_; }
  std::uint64_t boundedCycles() const { return bounded_cycles_; }

 private:
  AdmittanceConfig config_;
  SE3 X_;
  Vector6 twist_ = Vector6::Zero(), acc_ = Vector6::Zero();
  std::uint64_t bounded_cycles_ = 0;
};

}  // namespace bimanual::admittance
