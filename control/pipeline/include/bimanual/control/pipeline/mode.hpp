// The operating modes of the system: the controller runs one per cycle, the firmware's state
// machine switches between them, telemetry publishes them and mode-switch commands name them.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace bimanual {

enum class Mode : std::uint8_t {
  kBoot = 0,
  kIdle = 1,      // hold / gravity compensation
  kTeleop = 2,    // independent teleoperation of each arm
  kBimanual = 3,  // grasp established: SEIKO acts on the object
  kRelease = 4,
  kFault = 5,  // latched damped hold until a reset command
};
inline constexpr std::uint8_t kModeCount = 6;

// Lower-case name ("boot", "idle", "teleop", "bimanual", "release", "fault"), or "unknown".
const char* modeName(std::uint8_t mode_id) noexcept;
inline const char* modeName(Mode mode) noexcept {
  return modeName(static_cast<std::uint8_t>(mode));
}
std::optional<Mode> modeFromName(std::string_view name) noexcept;

}  // namespace bimanual
