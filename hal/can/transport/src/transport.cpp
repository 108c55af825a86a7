#include "bimanual/hal/can/transport/transport.hpp"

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

}  // namespace bimanual::hal::can
