// A bus gremlin: a CanTransport decorator that damages the frames a node sends, to test the
// other side's reactions. Deterministic for a given seed. Faults are scheduled in device cycles:
// a cycle starts with each frame whose id equals `cycle_id` (the first state frame of a device
// cycle), or with every frame when cycle_id == 0.
//
// Fault classes: drop (a probability per cycle, or a burst of cycles), delay (frames of a window
// released `delay_cycles` later), duplicate, reorder (each other cycle's frames held until after
// the next cycle's), corrupt (bit flip / truncation / CRC damage), babble (a flood of junk frames
// per cycle), silent (stops sending from a cycle on), bus-off (sends a CAN_ERR_BUSOFF error frame,
// then silent).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "bimanual/hal/can/transport/transport.hpp"

namespace bimanual::hal::can {

struct FaultWindow {
  static constexpr std::uint64_t kForever = std::numeric_limits<std::uint64_t>::max();
  std::uint64_t start = 0;
  std::uint64_t length = 0;  // 0 = disabled
  constexpr bool contains(std::uint64_t c) const noexcept {
    return length != 0 && c >= start && c - start < length;
  }
};

struct GremlinConfig {
  std::uint64_t seed = 1;
  std::uint32_t cycle_id = 0;
  double drop_probability = 0.0;  // per cycle, all its frames
  FaultWindow drop_burst;
  FaultWindow delay;
  std::uint32_t delay_cycles = 2;
  FaultWindow duplicate;
  FaultWindow reorder;
  FaultWindow corrupt;
  std::uint32_t corrupt_every = 1;  // every Nth frame inside the window
  FaultWindow babble;
  std::uint32_t babble_frames_per_cycle = 50;
  std::uint32_t babble_id = 0x7FF;
  std::uint64_t silent_from = FaultWindow::kForever;
  std::uint64_t bus_off_at = FaultWindow::kForever;
};

struct GremlinCounters {
  std::uint64_t cycles = 0;
  std::uint64_t passed = 0;
  std::uint64_t dropped = 0;
  std::uint64_t delayed = 0;
  std::uint64_t duplicated = 0;
  std::uint64_t reordered = 0;
  std::uint64_t corrupted = 0;
  std::uint64_t babbled = 0;
  std::uint64_t silenced = 0;
  std::uint64_t bus_off_sent = 0;
};

class Gremlin final : public CanTransport {
 public:
  Gremlin(CanTransport& inner, const GremlinConfig& config) noexcept;

  Status send(const CanFrame& frame) noexcept override;
  RxResult receive(CanFrame& out) noexcept override { return inner_.receive(out); }
  BusState busState() const noexcept override { return inner_.busState(); }
  void clearBusState() noexcept override { inner_.clearBusState(); }
  const TransportCounters& counters() const noexcept override { return inner_.counters(); }

  const GremlinCounters& gremlinCounters() const noexcept { return g_; }
  // Current cycle index (0 before the first cycle starts... counts from 0 at the first cycle).
  std::uint64_t cycle() const noexcept { return cycle_; }
  void setConfig(const GremlinConfig& config) noexcept { config_ = config; }

 private:
  struct Held {
    std::uint64_t release_cycle = 0;  // sent at the start of this cycle, before its own frames
    CanFrame frame;
  };
  void beginCycle() noexcept;
  void releaseHeld() noexcept;
  bool hold(const CanFrame& f, std::uint64_t release) noexcept;
  void corruptFrame(CanFrame& f) noexcept;
  std::uint64_t random() noexcept;
  double uniform() noexcept;

  CanTransport& inner_;
  GremlinConfig config_;
  GremlinCounters g_{};
  std::uint64_t cycle_ = 0;
  bool started_ = false;
  bool drop_this_cycle_ = false;
  std::uint64_t rng_;
  std::uint64_t frames_in_corrupt_ = 0;
  std::uint32_t corrupt_kind_ = 0;
  std::array<Held, 256> held_{};
  std::size_t held_count_ = 0;
};

}  // namespace bimanual::hal::can
