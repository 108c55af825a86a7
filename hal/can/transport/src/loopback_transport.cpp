#include "bimanual/hal/can/transport/loopback_transport.hpp"

namespace bimanual::hal::can {

void LoopbackBus::attach(LoopbackTransport* t) noexcept {
  for (auto& e : endpoints_) {
    if (e == nullptr) {
      e = t;
      return;
    }
  }
}

void LoopbackBus::detach(LoopbackTransport* t) noexcept {
  for (auto& e : endpoints_)
    if (e == t) e = nullptr;
}

void LoopbackBus::deliver(const LoopbackTransport* from, const CanFrame& f) noexcept {
  CanFrame stamped = f;
  stamped.timestamp_ns = now_ns_;
  for (auto* e : endpoints_)
    if (e != nullptr && e != from) e->push(stamped);
}

void LoopbackBus::broadcastError(std::uint32_t error_class, std::uint8_t crtl_detail) noexcept {
  CanFrame f;
  f.id = error_class;
  f.flags = kFlagError;
  f.len = kErrFrameLength;
  f.data[1] = crtl_detail;
  deliver(nullptr, f);
}

LoopbackTransport::LoopbackTransport(LoopbackBus& bus) noexcept : bus_(bus) { bus_.attach(this); }
LoopbackTransport::~LoopbackTransport() { bus_.detach(this); }

Status LoopbackTransport::send(const CanFrame& frame) noexcept {
  if (frame.len > kMaxFdPayload || (!frame.fd() && frame.len > 8 && !frame.error())) {
    ++counters_.tx_dropped;
    return Status{StatusCode::kInvalidArgument, "can: frame length invalid"};
  }
  ++counters_.tx_frames;
  bus_.deliver(this, frame);
  return Status::Ok();
}

void LoopbackTransport::push(const CanFrame& f) noexcept {
  if (count_ == kQueueDepth) {
    ++counters_.rx_overflows;  // like a socket receive buffer overflow: the newest is lost
    return;
  }
  queue_[(head_ + count_) % kQueueDepth] = f;
  ++count_;
}

RxResult LoopbackTransport::receive(CanFrame& out) noexcept {
  if (count_ == 0) return RxResult::kEmpty;
  out = queue_[head_];
  head_ = (head_ + 1) % kQueueDepth;
  --count_;
  if (out.error()) {
    ++counters_.rx_error_frames;
    const BusState before = bus_state_;
    bus_state_ = busStateFromErrorFrame(out, bus_state_);
    if (bus_state_ == BusState::kBusOff && before != BusState::kBusOff) ++counters_.bus_off_events;
    return RxResult::kError;
  }
  ++counters_.rx_frames;
  return RxResult::kFrame;
}

}  // namespace bimanual::hal::can
