// The one monotonic clock of the project: CLOCK_MONOTONIC in ns, read and slept on. The HAL's time
// stamps, the loop's clock (firmware/rt PeriodicClock), SEIKO's and the controller's timings and
// the tools all read time through it, so they share one time base. Real-time safe: on Linux
// clock_gettime(CLOCK_MONOTONIC) is served by the vDSO (no system call, no lock, no allocation) and
// cannot fail for a valid clock id.
#pragma once

#include <cstdint>
#include <ctime>

namespace bimanual::hal {

inline std::int64_t monotonicNs() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

// Sleeps until the absolute time t_ns of monotonicNs() (clock_nanosleep with TIMER_ABSTIME, so a
// periodic caller's jitter never accumulates); returns at once if t_ns has passed. A signal that
// interrupts the sleep resumes it.
inline void sleepUntilNs(std::int64_t t_ns) noexcept {
  const timespec ts{static_cast<time_t>(t_ns / 1000000000), static_cast<long>(t_ns % 1000000000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
  }
}

}  // namespace bimanual::hal
