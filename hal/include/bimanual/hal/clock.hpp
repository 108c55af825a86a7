// The one monotonic clock reader of the project: CLOCK_MONOTONIC in ns. The HAL's time stamps,
// the loop's clock (firmware/rt PeriodicClock), SEIKO's and the controller's timings and the tools
// all read time through it, so they share one time base.
// Real-time safe: on Linux clock_gettime(CLOCK_MONOTONIC) is served by the vDSO (no system call,
// no lock, no allocation) and cannot fail for a valid clock id.
#pragma once

#include <cstdint>
#include <ctime>

namespace bimanual::hal {

inline std::int64_t monotonicNs() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

}  // namespace bimanual::hal
