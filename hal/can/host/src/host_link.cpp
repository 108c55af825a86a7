#include "bimanual/hal/can/host/host_link.hpp"

#include <ctime>

namespace bimanual::hal::can {

void HostLink::latch(const char* reason) noexcept {
  if (life_.state() != Lifecycle::kRunning) return;
  life_.fault();
  fault_reason_ = reason;
  ++counters_.faults_latched;
}

void HostLink::forgetStream(std::size_t discard_budget) noexcept {
  have_sample_ = false;
  start_sample_unread_ = false;
  missing_ = 0;
  command_sent_ = false;
  CanFrame f;
  for (std::size_t i = 0; i < discard_budget; ++i) {
    const RxResult r = transport_.receive(f);
    if (r == RxResult::kEmpty || r == RxResult::kFailed) break;
  }
  transport_.clearBusState();
  fault_reason_ = "";
}

void HostLink::sleepOneMillisecond() noexcept {
  const timespec ms{0, 1000000};
  nanosleep(&ms, nullptr);
}

ReadOutcome HostLink::account(bool fresh, int max_missing) noexcept {
  const bool first = start_sample_unread_;
  start_sample_unread_ = false;
  if (fresh || first) {
    missing_ = 0;
    return ReadOutcome::kFresh;
  }
  if (life_.state() != Lifecycle::kRunning || !command_sent_) return ReadOutcome::kWaiting;
  ++missing_;
  ++counters_.stale_reads;
  if (missing_ < max_missing) return ReadOutcome::kMissed;
  latch(text_.missing);
  return ReadOutcome::kMissedLatched;
}

Status HostLink::readStatus(bool fresh) const noexcept {
  if (life_.state() == Lifecycle::kFault) return Status{StatusCode::kFault, fault_reason_};
  if (!have_sample_) return Status{StatusCode::kNotReady, text_.no_state_yet};
  if (!fresh && missing_ > 0) return Status{StatusCode::kStale, text_.stale};
  return Status::Ok();
}

Status HostLink::requireReadable() const noexcept {
  if (life_.state() != Lifecycle::kRunning && life_.state() != Lifecycle::kFault)
    return Status{StatusCode::kInvalidState, text_.read_before_start};
  return Status::Ok();
}

Status HostLink::send(const CanFrame& frame, std::uint16_t sequence) noexcept {
  if (Status s = transport_.send(frame); !s.ok()) {
    ++counters_.tx_failures;
    return s;
  }
  command_seq_ = sequence;
  command_sent_ = true;
  ++counters_.commands_sent;
  return Status::Ok();
}

Status HostLink::clearFault() noexcept { return life_.reset(); }

}  // namespace bimanual::hal::can
