// Bookkeeping shared by the CAN drivers: rejection counters, missing-cycle detection with a
// latched fault, and the command success rate. Plain values, no allocation.
#pragma once

#include <array>
#include <cstdint>

#include "bimanual/hal/can/codec/protocol.hpp"

namespace bimanual::hal::can {

struct CanLinkCounters {
  std::uint64_t frames_accepted = 0;   // valid, in-order frames used
  std::uint64_t states_completed = 0;  // full state samples assembled
  std::uint64_t rejected_length = 0;
  std::uint64_t rejected_not_fd = 0;
  std::uint64_t rejected_id = 0;  // passed the kernel filter but not one of ours
  std::uint64_t rejected_checksum = 0;
  std::uint64_t rejected_version = 0;
  std::uint64_t rejected_mode = 0;
  std::uint64_t rejected_reserved = 0;
  std::uint64_t rejected_range = 0;
  std::uint64_t duplicates = 0;    // sequence equal to the last accepted
  std::uint64_t out_of_order = 0;  // sequence older than the last accepted
  std::uint64_t lost_frames = 0;   // state samples skipped (sequence gaps)
  std::uint64_t stale_reads = 0;   // read() calls without a fresh sample (after the first)
  std::uint64_t error_frames = 0;
  std::uint64_t bus_off = 0;
  std::uint64_t faults_latched = 0;
  std::uint64_t commands_sent = 0;
  std::uint64_t tx_failures = 0;
  std::uint64_t invalid_commands = 0;  // NaN/Inf commands refused
  std::uint64_t saturated_commands = 0;
  std::uint64_t rx_budget_exhausted = 0;  // read() stopped draining at max_frames_per_read

  std::uint64_t rejectedCorrupt() const noexcept {
    return rejected_length + rejected_not_fd + rejected_checksum + rejected_version +
           rejected_mode + rejected_reserved + rejected_range;
  }
  void countReject(CodecStatus s) noexcept {
    switch (s) {
      case CodecStatus::kBadLength:
        ++rejected_length;
        break;
      case CodecStatus::kNotFd:
        ++rejected_not_fd;
        break;
      case CodecStatus::kBadId:
        ++rejected_id;
        break;
      case CodecStatus::kBadChecksum:
        ++rejected_checksum;
        break;
      case CodecStatus::kBadVersion:
        ++rejected_version;
        break;
      case CodecStatus::kBadMode:
        ++rejected_mode;
        break;
      case CodecStatus::kReservedNotZero:
        ++rejected_reserved;
        break;
      case CodecStatus::kOutOfRange:
      case CodecStatus::kInvalidInput:
        ++rejected_range;
        break;
      case CodecStatus::kOk:
        break;
    }
  }
};

// Success of the last 100 command cycles (libfranka's control_command_success_rate).
class SuccessWindow {
 public:
  static constexpr int kWindow = 100;
  void reset() noexcept {
    bits_.fill(1);
    sum_ = kWindow;
    pos_ = 0;
  }
  void push(bool ok) noexcept {
    const std::uint8_t v = ok ? 1 : 0;
    sum_ += v - bits_[pos_];
    bits_[pos_] = v;
    pos_ = (pos_ + 1) % kWindow;
  }
  double rate() const noexcept { return static_cast<double>(sum_) / kWindow; }

 private:
  std::array<std::uint8_t, kWindow> bits_ = filled();
  int sum_ = kWindow;
  int pos_ = 0;
  static constexpr std::array<std::uint8_t, kWindow> filled() noexcept {
    std::array<std::uint8_t, kWindow> a{};
    a.fill(1);
    return a;
  }
};

// Accepts a stream frame by sequence: first frame after a reset is taken as is; then only
// newer ones. Counts duplicates / out-of-order; returns the gap for accepted frames.
struct SequenceGate {
  bool have = false;
  std::uint16_t last = 0;
  // true if `seq` may be used; `missing` = frames skipped since the last accepted one.
  bool admit(std::uint16_t seq, CanLinkCounters& c, std::uint16_t* missing = nullptr) noexcept {
    if (!have) {
      have = true;
      last = seq;
      if (missing != nullptr) *missing = 0;
      return true;
    }
    const SequenceCheck chk = checkSequence(last, seq);
    if (chk.verdict == SequenceVerdict::kDuplicate) {
      ++c.duplicates;
      return false;
    }
    if (chk.verdict == SequenceVerdict::kOld) {
      ++c.out_of_order;
      return false;
    }
    last = seq;
    if (missing != nullptr) *missing = chk.missing;
    return true;
  }
  // Would `seq` be admitted (no state change)?
  bool wouldAdmit(std::uint16_t seq) const noexcept {
    return !have || checkSequence(last, seq).accept();
  }
};

}  // namespace bimanual::hal::can
