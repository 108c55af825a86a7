// The loop's one exit for telemetry: two preallocated SPSC rings (cycle samples and state-machine
// events). The real-time thread pushes (wait-free, no allocation, no I/O); a telemetry target
// (firmware/telemetry publishes to DDS) pops on its own thread. The loop knows nothing beyond.
//
// Decimation per topic: a sample is wanted when cycle % decimation == 0 for some topic (0 turns a
// topic off). Samples no topic wants are skipped (counted) and take no ring space; a full ring
// drops the sample and counts it.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>

#include "bimanual/firmware/loop/spsc_ring.hpp"
#include "bimanual/firmware/loop/telemetry_types.hpp"

namespace bimanual::firmware {

struct TelemetryDecimation {
  std::uint32_t arm_state = 1;
  std::uint32_t object_state = 1;
  std::uint32_t seiko_status = 1;
  std::uint32_t loop_stats = 10;
};

// True when a topic of this decimation publishes `cycle`.
constexpr bool onTopic(std::uint32_t decimation, std::uint64_t cycle) noexcept {
  return decimation != 0 && cycle % decimation == 0;
}

struct TelemetryRingConfig {
  std::size_t sample_ring_capacity = 1024;  // power of two
  std::size_t event_ring_capacity = 256;    // power of two
  TelemetryDecimation decimation{};
};

class TelemetryRings {
 public:
  // Init phase: allocates both rings.
  explicit TelemetryRings(const TelemetryRingConfig& config = {})
      : config_(config),
        samples_(config.sample_ring_capacity),
        events_(config.event_ring_capacity) {}

  // --- producer (the loop thread) ---
  bool wanted(std::uint64_t cycle) const noexcept {
    const TelemetryDecimation& d = config_.decimation;
    return onTopic(d.arm_state, cycle) || onTopic(d.object_state, cycle) ||
           onTopic(d.seiko_status, cycle) || onTopic(d.loop_stats, cycle);
  }
  // False only when the sample was dropped because the ring was full.
  bool push(const TelemetrySample& sample) noexcept {
    if (!wanted(sample.cycle)) {
      skipped_.store(skipped_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
      return true;
    }
    return samples_.tryPush(sample);
  }
  bool pushEvent(const EventSample& event) noexcept { return events_.tryPush(event); }

  // --- consumer (one telemetry thread) ---
  bool popSample(TelemetrySample& out) noexcept { return samples_.tryPop(out); }
  bool popEvent(EventSample& out) noexcept { return events_.tryPop(out); }

  const TelemetryRingConfig& config() const noexcept { return config_; }
  const SpscRing<TelemetrySample>& samples() const noexcept { return samples_; }
  const SpscRing<EventSample>& events() const noexcept { return events_; }
  std::uint64_t skipped() const noexcept { return skipped_.load(std::memory_order_relaxed); }

 private:
  TelemetryRingConfig config_;
  SpscRing<TelemetrySample> samples_;
  SpscRing<EventSample> events_;
  std::atomic<std::uint64_t> skipped_{0};  // written by the producer only
};

}  // namespace bimanual::firmware
