// Safety monitor of the loop: decides each cycle whether a fault must be raised, from the HAL
// statuses, the freshness of the states, the measured values and the controller's health. It
// never allocates; the verdict is a FaultCode plus a detail (arm index, joint index).
//
// The reaction to a fault is the damped hold (dampedHold below): gravity compensation when the
// backend does not do it, the last valid contact wrench feed-forward (so that a held object is
// not dropped at once), and joint damping; clamped to the torque limits. It is computed from the
// last valid state, so a NaN or a stale sample never reaches the motors.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "bimanual/firmware/loop/state_machine.hpp"
#include "bimanual/hal/arm.hpp"
#include "bimanual/hal/haptic.hpp"

namespace bimanual::firmware {

struct SafetyConfig {
  int stale_cycles = 3;                 // consecutive cycles without a fresh state
  int seiko_failure_cycles = 20;        // consecutive SEIKO failures
  int overrun_cycles = 5;               // consecutive missed deadlines
  double joint_position_margin = 0.02;  // rad beyond the hard limit
  double joint_velocity_ratio = 1.2;    // times dq_max
  hal::JointVector hold_damping =
      (hal::JointVector() << 20, 20, 20, 20, 4, 4, 2).finished();  // N*m*s/rad
};

struct SafetyVerdict {
  FaultCode fault = FaultCode::kNone;
  std::uint16_t detail = 0;
  bool ok() const { return fault == FaultCode::kNone; }
};

// Per-device freshness: a state is fresh when its sequence advanced and the read was ok.
class FreshnessTracker {
 public:
  // Returns the number of consecutive cycles without a fresh state after this read.
  int update(bool read_ok, std::uint64_t sequence) {
    const bool fresh = read_ok && (!seen_ || sequence != last_sequence_);
    if (fresh) {
      seen_ = true;
      last_sequence_ = sequence;
      stale_ = 0;
    } else {
      ++stale_;
    }
    return stale_;
  }
  bool seen() const { return seen_; }
  int stale() const { return stale_; }

 private:
  bool seen_ = false;
  std::uint64_t last_sequence_ = 0;
  int stale_ = 0;
};

template <int N>
inline bool allFinite(const Eigen::Matrix<double, N, 1>& v) {
  return v.allFinite();
}

inline bool finiteState(const hal::ArmState& s) {
  return s.q.allFinite() && s.dq.allFinite() && s.tau_J.allFinite() && s.F_ext_hand.allFinite();
}

inline bool finiteState(const hal::HapticState& s) {
  return s.position.allFinite() && s.rotation.allFinite() && s.linear_velocity.allFinite() &&
         s.angular_velocity.allFinite() && std::isfinite(s.gripper_angle);
}

// First joint whose measured position or velocity is beyond its hard limit, or -1.
inline int jointLimitBreach(const hal::ArmState& s, const hal::ArmLimits& l,
                            const SafetyConfig& c) {
  for (int j = 0; j < hal::kArmJoints; ++j) {
    if (s.q(j) < l.q_min(j) - c.joint_position_margin) return j;
    if (s.q(j) > l.q_max(j) + c.joint_position_margin) return j;
    if (std::abs(s.dq(j)) > c.joint_velocity_ratio * l.dq_max(j)) return j;
  }
  return -1;
}

// The damped hold: tau = tau_hold_ff - D dq, clamped to +-tau_max. tau_hold_ff is gravity (when
// the backend does not compensate it) plus the last valid contact feed-forward, both evaluated at
// the last valid state by the caller. A non-finite dq contributes no damping.
inline hal::JointVector dampedHold(const hal::JointVector& tau_hold_ff, const hal::JointVector& dq,
                                   const hal::JointVector& damping,
                                   const hal::JointVector& tau_max) {
  hal::JointVector tau = tau_hold_ff;
  if (dq.allFinite()) tau -= damping.cwiseProduct(dq);
  for (int j = 0; j < hal::kArmJoints; ++j) {
    if (!std::isfinite(tau(j))) tau(j) = 0.0;
    tau(j) = std::clamp(tau(j), -tau_max(j), tau_max(j));
  }
  return tau;
}

}  // namespace bimanual::firmware
