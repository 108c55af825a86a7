// In-process CAN "bus" for unit tests: every frame sent by one endpoint is delivered to every
// other endpoint attached to the same bus (like a real bus, no echo to the sender). Fixed-size
// queues, no allocation after construction. Single-threaded: all endpoints of one bus must be
// used from one thread (tests drive host and device side in turn).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "bimanual/hal/can/transport/transport.hpp"

namespace bimanual::hal::can {

class LoopbackTransport;

class LoopbackBus {
 public:
  static constexpr std::size_t kMaxEndpoints = 8;
  // Time stamp given to delivered frames (tests advance it; 0 by default).
  void setTime(std::int64_t ns) noexcept { now_ns_ = ns; }
  std::int64_t time() const noexcept { return now_ns_; }
  // Delivers an error frame to every endpoint (simulates the controller reporting, e.g., bus-off).
  void broadcastError(std::uint32_t error_class, std::uint8_t crtl_detail = 0) noexcept;

 private:
  friend class LoopbackTransport;
  void attach(LoopbackTransport* t) noexcept;
  void detach(LoopbackTransport* t) noexcept;
  void deliver(const LoopbackTransport* from, const CanFrame& f) noexcept;
  std::array<LoopbackTransport*, kMaxEndpoints> endpoints_{};
  std::int64_t now_ns_ = 0;
};

class LoopbackTransport final : public CanTransport {
 public:
  static constexpr std::size_t kQueueDepth = 512;
  explicit LoopbackTransport(LoopbackBus& bus) noexcept;
  ~LoopbackTransport() override;
  LoopbackTransport(const LoopbackTransport&) = delete;
  LoopbackTransport& operator=(const LoopbackTransport&) = delete;

  Status send(const CanFrame& frame) noexcept override;
  RxResult receive(CanFrame& out) noexcept override;
  BusState busState() const noexcept override { return bus_state_; }
  void clearBusState() noexcept override { bus_state_ = BusState::kActive; }
  const TransportCounters& counters() const noexcept override { return counters_; }

  std::size_t pending() const noexcept { return count_; }

 private:
  friend class LoopbackBus;
  void push(const CanFrame& f) noexcept;
  LoopbackBus& bus_;
  std::array<CanFrame, kQueueDepth> queue_{};
  std::size_t head_ = 0, count_ = 0;
  BusState bus_state_ = BusState::kActive;
  TransportCounters counters_{};
};

}  // namespace bimanual::hal::can
