#include "bimanual/hal/can/device/gremlin.hpp"

namespace bimanual::hal::can {

Gremlin::Gremlin(CanTransport& inner, const GremlinConfig& config) noexcept
    : inner_(inner), config_(config), rng_(config.seed ^ 0x9E3779B97F4A7C15ull) {}

std::uint64_t Gremlin::random() noexcept {  // splitmix64
  std::uint64_t z = (rng_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double Gremlin::uniform() noexcept {
  return static_cast<double>(random() >> 11) * (1.0 / 9007199254740992.0);
}

bool Gremlin::hold(const CanFrame& f, std::uint64_t release) noexcept {
  if (held_count_ == held_.size()) return false;
  held_[held_count_++] = Held{release, f};
  return true;
}

void Gremlin::releaseHeld() noexcept {
  std::size_t keep = 0;
  for (std::size_t i = 0; i < held_count_; ++i) {
    if (held_[i].release_cycle <= cycle_) {
      (void)inner_.send(held_[i].frame);
    } else {
      held_[keep++] = held_[i];
    }
  }
  held_count_ = keep;
}

void Gremlin::corruptFrame(CanFrame& f) noexcept {
  switch (corrupt_kind_++ % 3) {
    case 0: {  // one flipped payload bit (header or values)
      const std::uint64_t bit = random() % (60u * 8u);
      f.data[bit / 8] = static_cast<std::uint8_t>(f.data[bit / 8] ^ (1u << (bit % 8)));
      break;
    }
    case 1:  // truncated: a shorter valid FD length
      f.len = 48;
      break;
    default: {  // damaged checksum
      const std::uint64_t bit = random() % 32u;
      f.data[60 + bit / 8] = static_cast<std::uint8_t>(f.data[60 + bit / 8] ^ (1u << (bit % 8)));
      break;
    }
  }
}

void Gremlin::beginCycle() noexcept {
  ++g_.cycles;
  releaseHeld();
  drop_this_cycle_ = config_.drop_burst.contains(cycle_) ||
                     (config_.drop_probability > 0.0 && uniform() < config_.drop_probability);
  if (cycle_ == config_.bus_off_at) {
    CanFrame err;
    err.id = kErrBusOff;
    err.flags = kFlagError;
    err.len = kErrFrameLength;
    (void)inner_.send(err);
    ++g_.bus_off_sent;
  }
  if (config_.babble.contains(cycle_) && cycle_ < config_.silent_from &&
      cycle_ < config_.bus_off_at) {
    for (std::uint32_t i = 0; i < config_.babble_frames_per_cycle; ++i) {
      CanFrame junk;
      junk.id = config_.babble_id & 0x7FFu;
      junk.flags = kFlagFd | kFlagBrs;
      junk.len = 64;
      for (std::size_t b = 0; b < junk.data.size(); b += 8) {
        const std::uint64_t r = random();
        for (std::size_t k = 0; k < 8; ++k)
          junk.data[b + k] = static_cast<std::uint8_t>(r >> (8 * k));
      }
      if (inner_.send(junk).ok()) ++g_.babbled;
    }
  }
}

Status Gremlin::send(const CanFrame& frame) noexcept {
  const bool starts = !frame.error() && (config_.cycle_id == 0 || frame.id == config_.cycle_id);
  if (starts) {
    if (started_) ++cycle_;
    started_ = true;
    beginCycle();
  }
  if (cycle_ >= config_.bus_off_at || cycle_ >= config_.silent_from) {
    ++g_.silenced;
    return Status::Ok();  // the node is gone; its software does not know
  }
  if (drop_this_cycle_) {
    ++g_.dropped;
    return Status::Ok();
  }
  CanFrame f = frame;
  if (config_.corrupt.contains(cycle_)) {
    const std::uint32_t every = config_.corrupt_every == 0 ? 1 : config_.corrupt_every;
    if (frames_in_corrupt_++ % every == 0) {
      corruptFrame(f);
      ++g_.corrupted;
    }
  }
  if (config_.delay.contains(cycle_) && hold(f, cycle_ + config_.delay_cycles)) {
    ++g_.delayed;
    return Status::Ok();
  }
  // Reorder: each other cycle's frames are sent after the next cycle's.
  if (config_.reorder.contains(cycle_) && (cycle_ - config_.reorder.start) % 2 == 0 &&
      hold(f, cycle_ + 2)) {
    ++g_.reordered;
    return Status::Ok();
  }
  const Status s = inner_.send(f);
  ++g_.passed;
  if (config_.duplicate.contains(cycle_)) {
    (void)inner_.send(f);
    ++g_.duplicated;
  }
  return s;
}

}  // namespace bimanual::hal::can
