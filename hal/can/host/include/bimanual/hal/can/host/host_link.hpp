// The host side of one device's CAN link, shared by CanArm and CanHaptic: the lifecycle and its
// latched fault, the counters, the bounded drain of the receive queue, the missing-cycle rule of
// read() and the command sequence. The drivers add what differs: how frames become a sample and
// what a command carries. No allocation; the transport must outlive the link.
#pragma once

#include <cstddef>
#include <cstdint>

#include "bimanual/hal/can/codec/link.hpp"
#include "bimanual/hal/can/transport/transport.hpp"
#include "bimanual/hal/lifecycle.hpp"

namespace bimanual::hal::can {

// What the link reports, per driver (static strings naming the driver).
struct HostLinkText {
  const char* receive_failed;  // the transport failed to receive
  const char* bus_off;         // the controller went bus-off
  const char* missing;         // max_missing_cycles reads without a fresh state
  const char* no_state_yet;    // read() before any state arrived
  const char* stale;           // read() without a fresh state this cycle
  const char* no_first_state;  // start() got no answer within start_timeout_ms
  const char* read_before_start;
};

// What read()'s accounting concluded for this cycle.
enum class ReadOutcome : std::uint8_t {
  kFresh,          // a new sample (or start()'s first one)
  kWaiting,        // nothing yet, and no command sent: not counted
  kMissed,         // no fresh sample after a command: counted
  kMissedLatched,  // ... and this miss latched the fault
};

class HostLink {
 public:
  HostLink(CanTransport& transport, const HostLinkText& text) noexcept
      : transport_(transport), text_(text) {}

  LifecycleTracker& life() noexcept { return life_; }
  const LifecycleTracker& life() const noexcept { return life_; }
  CanLinkCounters& counters() noexcept { return counters_; }
  const CanLinkCounters& counters() const noexcept { return counters_; }
  const char* faultReason() const noexcept { return fault_reason_; }
  int missing() const noexcept { return missing_; }
  std::uint16_t commandSequence() const noexcept { return command_seq_; }
  std::uint16_t nextCommandSequence() const noexcept {
    return static_cast<std::uint16_t>(command_seq_ + 1);
  }

  // Latches a fault with `reason` (static storage) while running; counted once.
  void latch(const char* reason) noexcept;

  // Reads at most `budget` frames; error frames are counted, a receive failure and bus-off latch.
  // on_frame(const CanFrame&) returns true when the frame completed a new sample.
  template <class OnFrame>
  bool drain(std::size_t budget, OnFrame&& on_frame) noexcept {
    bool fresh = false;
    CanFrame f;
    std::size_t n = 0;
    for (; n < budget; ++n) {
      const RxResult r = transport_.receive(f);
      if (r == RxResult::kEmpty) break;
      if (r == RxResult::kFailed) {
        latch(text_.receive_failed);
        break;
      }
      if (r == RxResult::kError) {
        ++counters_.error_frames;
        continue;
      }
      if (on_frame(f)) {
        have_sample_ = true;
        fresh = true;
      }
    }
    if (n == budget) ++counters_.rx_budget_exhausted;
    if (transport_.busState() == BusState::kBusOff) {
      if (life_.state() == Lifecycle::kRunning) ++counters_.bus_off;
      latch(text_.bus_off);
    }
    return fresh;
  }

  // Starts a new session: frames queued before now belong to an earlier one and are discarded
  // (at most `discard_budget`), the bus state is cleared and the accounting restarts.
  void forgetStream(std::size_t discard_budget) noexcept;

  // After life().start() and forgetStream(): waits (outside the loop) up to timeout_ms for the
  // first state, calling drain_once() every millisecond. With timeout_ms 0 it does not wait.
  template <class DrainOnce>
  Status awaitFirstState(int timeout_ms, DrainOnce&& drain_once) {
    for (int waited = 0; waited < timeout_ms && !have_sample_; ++waited) {
      sleepOneMillisecond();
      (void)drain_once();
    }
    if (timeout_ms > 0 && !have_sample_) {
      (void)life_.stop();
      return Status{StatusCode::kNotReady, text_.no_first_state};
    }
    start_sample_unread_ = have_sample_;
    return Status::Ok();
  }

  // read()'s rule: start()'s sample counts as fresh once; after a command, each read without a
  // fresh sample is a miss, and max_missing consecutive misses latch the fault.
  ReadOutcome account(bool fresh, int max_missing) noexcept;
  // The status read() returns after account().
  Status readStatus(bool fresh) const noexcept;
  Status requireReadable() const noexcept;

  // Sends one command frame; on success it becomes the command sequence.
  Status send(const CanFrame& frame, std::uint16_t sequence) noexcept;
  Status clearFault() noexcept;  // reset(): kFault -> kRunning

 private:
  static void sleepOneMillisecond() noexcept;

  CanTransport& transport_;
  HostLinkText text_;
  LifecycleTracker life_;
  CanLinkCounters counters_{};
  const char* fault_reason_ = "";
  bool have_sample_ = false;
  bool start_sample_unread_ = false;  // start()'s sample, not yet returned by read()
  int missing_ = 0;
  bool command_sent_ = false;  // the reactive device answers commands: count misses after one
  std::uint16_t command_seq_ = 0;
};

}  // namespace bimanual::hal::can
