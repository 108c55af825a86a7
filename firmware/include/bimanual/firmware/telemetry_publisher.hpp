// The telemetry path: the real-time thread pushes TelemetrySample/EventSample into preallocated
// SPSC rings (wait-free, no allocation, no DDS); a publisher thread drains the rings and calls
// dds_write (which allocates on every call, so it must never run on the RT thread).
//
// Decimation per topic: a sample is published on a topic when cycle % decimation == 0 (0 turns the
// topic off). The producer side skips samples no topic wants, so they take no ring space. A full
// ring drops the sample and counts it; the drop counts are published in LoopStats_.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <thread>

#include "bimanual/firmware/spsc_ring.hpp"
#include "bimanual/firmware/telemetry_dds.hpp"
#include "bimanual/firmware/telemetry_types.hpp"

namespace bimanual::firmware {

struct TelemetryDecimation {
  std::uint32_t arm_state = 1;
  std::uint32_t object_state = 1;
  std::uint32_t seiko_status = 1;
  std::uint32_t loop_stats = 10;
};

struct TelemetryConfig {
  std::size_t sample_ring_capacity = 1024;  // power of two
  std::size_t event_ring_capacity = 256;    // power of two
  TelemetryDecimation decimation{};
  // How long the publisher thread sleeps when both rings are empty.
  std::chrono::microseconds idle_sleep{1000};
};

struct TelemetryStats {
  std::uint64_t samples_pushed = 0;   // accepted into the ring
  std::uint64_t samples_skipped = 0;  // wanted by no topic (decimation), not pushed
  std::uint64_t samples_dropped = 0;  // ring full
  std::uint64_t events_pushed = 0;
  std::uint64_t events_dropped = 0;
  std::uint64_t samples_drained = 0;   // popped by the publisher thread
  std::uint64_t writes = 0;            // successful dds_write calls
  std::uint64_t write_errors = 0;      // failed dds_write calls (e.g. timeout on a stalled reader)
  std::uint64_t publisher_cpu_ns = 0;  // CPU time of the publisher thread so far
};

class TelemetryPublisher {
 public:
  // Init phase: allocates the rings and creates topics and writers on the participant.
  TelemetryPublisher(const DdsParticipant& participant, const TelemetryConfig& config);
  ~TelemetryPublisher();
  TelemetryPublisher(const TelemetryPublisher&) = delete;
  TelemetryPublisher& operator=(const TelemetryPublisher&) = delete;

  // Starts / stops the publisher thread (stop drains what is left first). Not RT.
  void start();
  void stop();

  // --- real-time side (one producer thread): wait-free, allocation-free, never calls DDS ---
  // Returns false only when the sample was dropped because the ring was full.
  bool push(const TelemetrySample& sample) noexcept;
  bool pushEvent(const EventSample& event) noexcept;

  // --- consumer side: called by the publisher thread, or directly when no thread runs ---
  // Drains both rings and writes what decimation selects; returns the number of records popped.
  std::size_t drainOnce();

  TelemetryStats stats() const noexcept;
  const TelemetryConfig& config() const noexcept { return config_; }
  // Smallest number of matched readers over the telemetry and event writers (non-RT; used to wait
  // for subscribers before a test or tool starts producing).
  std::uint32_t matchedReaders() const;
  // True if the cycle is published on at least one topic.
  bool wanted(std::uint64_t cycle) const noexcept;

 private:
  struct Writers;
  void publishSample(const TelemetrySample& sample);
  void publishEvent(const EventSample& event);
  void write(dds_entity_t writer, const void* data);
  void run();

  TelemetryConfig config_;
  SpscRing<TelemetrySample> samples_;
  SpscRing<EventSample> events_;
  std::unique_ptr<Writers> writers_;
  std::atomic<std::uint64_t> skipped_{0};
  std::atomic<std::uint64_t> drained_{0};
  std::atomic<std::uint64_t> writes_{0};
  std::atomic<std::uint64_t> write_errors_{0};
  std::atomic<std::uint64_t> cpu_ns_{0};
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace bimanual::firmware
