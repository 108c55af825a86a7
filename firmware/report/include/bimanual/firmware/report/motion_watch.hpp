// The commanded and adapted object motion since the switch to bimanual mode, and the first cycle
// a shoulder delivers its configured limit: how far the object followed the operator before the
// limit bound, and how far SEIKO's adapted pose fell behind the command before and after (the
// paper's torque-limit experiments, §IV). observe() allocates nothing.
#pragma once

#include "bimanual/control/math/spatial.hpp"
#include "bimanual/firmware/loop/control_loop.hpp"

namespace bimanual::firmware {

struct MotionWatch {
  static constexpr double kBindRatio = 0.99;
  bool started = false;
  SE3 X_W_O_start;    // commanded object pose at the switch
  SE3 X_W_box_start;  // the simulated object at the start of the run (when observed)
  double bind_time = -1.0;
  Vector3 target_at_bind = Vector3::Zero(), adapted_at_bind = Vector3::Zero();
  double max_angle_before_bind = 0.0, max_angle = 0.0, max_distance = 0.0;
  Vector3 max_offset = Vector3::Zero();

  void begin(const SE3& X_W_box) { X_W_box_start = X_W_box; }
  // Rotation vector (rad, W axes) from the commanded pose at the switch to X.
  Vector3 rotationSinceSwitch(const SE3& X) const;
  void observe(double t, const ControlLoop& loop) noexcept;
};

}  // namespace bimanual::firmware
