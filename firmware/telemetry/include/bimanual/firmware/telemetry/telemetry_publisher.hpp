// The telemetry target: a publisher thread drains the loop's TelemetryRings (telemetry_rings.hpp)
// and calls dds_write, which allocates on every call, so it must never run on the RT thread. The
// drop counts of the rings are published in LoopStats_.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <thread>

#include "bimanual/firmware/loop/telemetry_rings.hpp"
#include "bimanual/firmware/loop/telemetry_types.hpp"
#include "bimanual/firmware/telemetry/telemetry_dds.hpp"

namespace bimanual::firmware {

struct TelemetryConfig : TelemetryRingConfig {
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

  // The rings the loop pushes into (ControlLoop::setTelemetry), and a test or tool too.
  TelemetryRings& rings() noexcept { return rings_; }

  // --- consumer side: called by the publisher thread, or directly when no thread runs ---
  // Drains both rings and writes what decimation selects; returns the number of records popped.
  std::size_t drainOnce();

  TelemetryStats stats() const noexcept;
  const TelemetryConfig& config() const noexcept { return config_; }
  // Smallest number of matched readers over the telemetry and event writers (non-RT; used to wait
  // for subscribers before a test or tool starts producing).
  std::uint32_t matchedReaders() const;

 private:
  struct Writers;
  void publishSample(const TelemetrySample& sample);
  void publishEvent(const EventSample& event);
  void write(dds_entity_t writer, const void* data);
  void run();

  TelemetryConfig config_;
  TelemetryRings rings_;
  std::unique_ptr<Writers> writers_;
  std::atomic<std::uint64_t> drained_{0};
  std::atomic<std::uint64_t> writes_{0};
  std::atomic<std::uint64_t> write_errors_{0};
  std::atomic<std::uint64_t> cpu_ns_{0};
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace bimanual::firmware
