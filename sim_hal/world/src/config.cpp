// Checks of sim::SimConfig that do not depend on where it came from (config/sim.yaml is read by
// firmware/config, sim_config.hpp).
#include "bimanual/sim_hal/world/config.hpp"

namespace bimanual::sim {

std::string hapticDelayError(const HapticSimConfig& haptic, double dt) {
  const double max_delay = kMaxHapticDelaySteps * dt;
  if (haptic.command_delay > max_delay + 1e-12 || haptic.feedback_delay > max_delay + 1e-12) {
    return "at most " + std::to_string(max_delay) + " s (" + std::to_string(kMaxHapticDelaySteps) +
           " steps of dt)";
  }
  return "";
}

}  // namespace bimanual::sim
