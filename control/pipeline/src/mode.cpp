#include "bimanual/control/pipeline/mode.hpp"

#include <array>

namespace bimanual {
namespace {
constexpr std::array<const char*, kModeCount> kModeNames = {"boot",     "idle",    "teleop",
                                                            "bimanual", "release", "fault"};
}  // namespace

const char* modeName(std::uint8_t mode_id) noexcept {
  return mode_id < kModeCount ? kModeNames[mode_id] : "unknown";
}

std::optional<Mode> modeFromName(std::string_view name) noexcept {
  for (std::uint8_t id = 0; id < kModeCount; ++id) {
    if (name == kModeNames[id]) return static_cast<Mode>(id);
  }
  return std::nullopt;
}

}  // namespace bimanual
