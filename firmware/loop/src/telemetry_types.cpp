#include "bimanual/firmware/loop/telemetry_types.hpp"

#include <algorithm>

namespace bimanual::firmware {

void setEventText(EventSample& event, std::string_view text) noexcept {
  const std::size_t n = std::min(text.size(), kEventTextSize - 1);
  std::copy_n(text.data(), n, event.text.data());
  std::fill(event.text.begin() + static_cast<std::ptrdiff_t>(n), event.text.end(), '\0');
}

}  // namespace bimanual::firmware
