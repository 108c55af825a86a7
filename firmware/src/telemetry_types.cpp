#include "bimanual/firmware/telemetry_types.hpp"

#include <algorithm>

namespace bimanual::firmware {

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

void setEventText(EventSample& event, std::string_view text) noexcept {
  const std::size_t n = std::min(text.size(), kEventTextSize - 1);
  std::copy_n(text.data(), n, event.text.data());
  std::fill(event.text.begin() + static_cast<std::ptrdiff_t>(n), event.text.end(), '\0');
}

}  // namespace bimanual::firmware
