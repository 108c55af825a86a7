#include "bimanual/firmware/report/motion_watch.hpp"

#include <algorithm>
#include <cmath>

#include "bimanual/control/math/lie.hpp"

namespace bimanual::firmware {

Vector3 MotionWatch::rotationSinceSwitch(const SE3& X) const {
  return lie::so3Log(X.R * X_W_O_start.R.transpose());
}

void MotionWatch::observe(double t, const ControlLoop& loop) noexcept {
  if (loop.stateMachine().mode() != Mode::kBimanual) return;
  const pipeline::ControllerOutputs& out = loop.outputs();
  if (!started) {
    started = true;
    X_W_O_start = out.X_W_O_commanded;
  }
  const double angle = lie::so3Angle(out.X_W_O_commanded.R.transpose() * out.X_W_O_adapted.R);
  max_angle = std::max(max_angle, angle);
  const Vector3 offset = out.X_W_O_adapted.p - out.X_W_O_commanded.p;
  max_distance = std::max(max_distance, offset.norm());
  max_offset = max_offset.cwiseMax(offset.cwiseAbs());
  if (bind_time >= 0.0) return;
  max_angle_before_bind = std::max(max_angle_before_bind, angle);
  for (int a = 0; a < 2; ++a) {
    if (std::abs(out.tau_total[a](ControlLoop::kShoulder)) >= kBindRatio * loop.shoulderLimit(a)) {
      bind_time = t;
      target_at_bind = rotationSinceSwitch(out.X_W_O_commanded);
      adapted_at_bind = rotationSinceSwitch(out.X_W_O_adapted);
    }
  }
}

}  // namespace bimanual::firmware
