// The loop's clock: absolute deadlines on CLOCK_MONOTONIC (hal::sleepUntilNs, so jitter never
// accumulates), overrun detection, and a fast mode for simulation that never sleeps
// and advances a simulated time by exactly one period per cycle (deterministic). It reads the time
// through hal::monotonicNs, the project's one clock reader.
#pragma once

#include <cstdint>

#include "bimanual/hal/clock.hpp"

namespace bimanual::firmware {

class PeriodicClock {
 public:
  PeriodicClock(std::int64_t period_ns, bool fast) : period_ns_(period_ns), fast_(fast) {}

  void start() {
    next_ns_ = hal::monotonicNs() + period_ns_;
    sim_ns_ = 0;
  }

  // Sleeps until the next deadline. Returns how late the previous cycle finished relative to
  // that deadline (<= 0: on time). A cycle that finished after its deadline is an overrun: the
  // deadline is then moved forward by whole periods (missed cycles are counted, not replayed).
  std::int64_t waitNext() {
    sim_ns_ += period_ns_;
    if (fast_) return 0;
    const std::int64_t lateness = hal::monotonicNs() - next_ns_;
    if (lateness > 0) {
      const std::int64_t missed = lateness / period_ns_ + 1;
      overruns_ += 1;
      missed_cycles_ += static_cast<std::uint64_t>(missed - 1);
      next_ns_ += missed * period_ns_;
    }
    hal::sleepUntilNs(next_ns_);
    wake_latency_ns_ = hal::monotonicNs() - next_ns_;
    next_ns_ += period_ns_;
    return lateness;
  }

  // Time of the current cycle: simulated in fast mode, monotonic otherwise.
  std::int64_t cycleTimeNs() const { return fast_ ? sim_ns_ : hal::monotonicNs(); }
  std::int64_t wakeLatencyNs() const { return wake_latency_ns_; }
  std::uint64_t overruns() const { return overruns_; }
  std::uint64_t missedCycles() const { return missed_cycles_; }
  std::int64_t periodNs() const { return period_ns_; }
  bool fast() const { return fast_; }

 private:
  std::int64_t period_ns_;
  bool fast_;
  std::int64_t next_ns_ = 0;
  std::int64_t sim_ns_ = 0;
  std::int64_t wake_latency_ns_ = 0;
  std::uint64_t overruns_ = 0;
  std::uint64_t missed_cycles_ = 0;
};

}  // namespace bimanual::firmware
