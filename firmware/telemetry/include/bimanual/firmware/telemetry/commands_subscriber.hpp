// The command path: a non-RT thread takes bimanual_msgs Command_ samples with dds_take into
// preallocated buffers, validates each (CommandValidator), answers every one on
// rt/bimanual/command_status, and passes accepted commands to the RT thread through an SPSC ring.
// The RT thread only calls popAccepted(): wait-free, allocation-free, DDS-free.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>

#include "bimanual/firmware/loop/commands.hpp"
#include "bimanual/firmware/loop/spsc_ring.hpp"
#include "bimanual/firmware/telemetry/telemetry_dds.hpp"

namespace bimanual::firmware {

struct CommandSubscriberConfig {
  CommandLimits limits{};
  std::size_t accepted_ring_capacity = 64;     // power of two
  std::chrono::milliseconds wait_timeout{50};  // waitset timeout of the command thread
};

struct CommandReport {
  CommandCounters counters;
  std::uint32_t last_rejected_seq = 0;
  RejectReason last_rejected_reason = RejectReason::kNone;
};

class CommandSubscriber {
 public:
  static constexpr std::size_t kTakeBatch = 16;

  CommandSubscriber(const DdsParticipant& participant, const CommandSubscriberConfig& config);
  ~CommandSubscriber();
  CommandSubscriber(const CommandSubscriber&) = delete;
  CommandSubscriber& operator=(const CommandSubscriber&) = delete;

  // Runs poll() on its own thread until stop().
  void start();
  void stop();

  // Waits up to timeout for commands, takes, validates and forwards them. Returns the number of
  // commands taken. Call from one non-RT thread only (the command thread when started).
  std::size_t poll(std::chrono::milliseconds timeout);
  // Validates one command as if it had arrived now (used by poll and by tests); returns the
  // verdict.
  RejectReason handle(const Command& command, std::int64_t now_ns);

  // --- real-time side (one consumer thread) ---
  bool popAccepted(Command& out) noexcept { return accepted_.tryPop(out); }
  // The ring of accepted commands, for the loop to take as a command source (its one consumer).
  SpscRing<Command>& accepted() noexcept { return accepted_; }

  // Snapshot of the counters (any thread).
  CommandReport report() const;

 private:
  struct Dds;
  void sendStatus(const Command& command, RejectReason reason);

  CommandSubscriberConfig config_;
  CommandValidator validator_;
  SpscRing<Command> accepted_;
  std::unique_ptr<Dds> dds_;
  mutable std::mutex report_mutex_;  // guards report_ (non-RT threads only)
  CommandReport report_;
  std::unique_ptr<ReaderThread> thread_;
};

}  // namespace bimanual::firmware
