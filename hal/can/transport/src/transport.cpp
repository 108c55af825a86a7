#include "bimanual/hal/can/transport/transport.hpp"

#include <ctime>

#include "bimanual/hal/clock.hpp"

namespace bimanual::hal::can {

const char* toString(BusState s) noexcept {
  switch (s) {
    case BusState::kActive:
      return "error_active";
    case BusState::kWarning:
      return "error_warning";
    case BusState::kPassive:
      return "error_passive";
    case BusState::kBusOff:
      return "bus_off";
  }
  return "unknown";
}

BusState busStateFromErrorFrame(const CanFrame& err, BusState current) noexcept {
  if (!err.error()) return current;
  // Bus-off dominates: once off, only a restart notification brings the bus back.
  if ((err.id & kErrBusOff) != 0) return BusState::kBusOff;
  if ((err.id & kErrRestarted) != 0) return BusState::kActive;
  if ((err.id & kErrCrtl) != 0 && err.len > 1) {
    const std::uint8_t c = err.data[1];
    if ((c & (kErrCrtlRxPassive | kErrCrtlTxPassive)) != 0) return BusState::kPassive;
    if ((c & (kErrCrtlRxWarning | kErrCrtlTxWarning)) != 0) return BusState::kWarning;
    if ((c & kErrCrtlActive) != 0 && current != BusState::kBusOff) return BusState::kActive;
  }
  return current;
}

std::int64_t realtimeMinusMonotonicNs() noexcept {
  timespec rt{};
  clock_gettime(CLOCK_REALTIME, &rt);
  const std::int64_t realtime_ns = static_cast<std::int64_t>(rt.tv_sec) * 1000000000 + rt.tv_nsec;
  return realtime_ns - monotonicNs();
}

}  // namespace bimanual::hal::can
