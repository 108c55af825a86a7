// The small interface every CAN transport implements (SocketCAN, in-process loopback, the fault
// injecting gremlin). send/receive are non-blocking and real-time safe: no allocation, no locks
// held across calls, no exceptions.
#pragma once

#include <cstdint>

#include "bimanual/hal/can/codec/frame.hpp"
#include "bimanual/hal/status.hpp"

namespace bimanual::hal::can {

// Controller state as far as the transport knows it (from error frames on SocketCAN).
enum class BusState : std::uint8_t { kActive, kWarning, kPassive, kBusOff };
const char* toString(BusState s) noexcept;

enum class RxResult : std::uint8_t {
  kFrame,   // `out` holds a data frame
  kError,   // `out` holds an error frame (flags & kFlagError); bus state updated
  kEmpty,   // nothing pending
  kFailed,  // transport failure (socket error); see lastErrno()
};

struct TransportCounters {
  std::uint64_t tx_frames = 0;
  std::uint64_t tx_dropped = 0;  // send refused (queue full / ENOBUFS / bus-off)
  std::uint64_t rx_frames = 0;
  std::uint64_t rx_error_frames = 0;
  std::uint64_t rx_overflows = 0;  // frames the kernel dropped for us (SO_RXQ_OVFL), if known
  std::uint64_t bus_off_events = 0;
};

class CanTransport {
 public:
  virtual ~CanTransport() = default;
  // Queues one frame; kCommunication when it cannot be queued now (never blocks).
  virtual Status send(const CanFrame& frame) noexcept = 0;
  // Takes the oldest pending frame, if any (never blocks).
  virtual RxResult receive(CanFrame& out) noexcept = 0;
  virtual BusState busState() const noexcept = 0;
  // Clears a remembered bus-off / passive state (after the controller was restarted).
  virtual void clearBusState() noexcept = 0;
  virtual const TransportCounters& counters() const noexcept = 0;
};

// Interprets a SocketCAN error frame (linux/can/error.h classes, reproduced as numbers so the
// codec side stays free of kernel headers) and returns the bus state it implies, or `current`.
BusState busStateFromErrorFrame(const CanFrame& err, BusState current) noexcept;

// CLOCK_REALTIME - CLOCK_MONOTONIC, ns, now: the kernel stamps received frames (SO_TIMESTAMPNS) on
// CLOCK_REALTIME, the HAL speaks CLOCK_MONOTONIC (hal::monotonicNs); a stamp minus this offset is
// on the monotonic clock. Real-time safe (both clocks via the vDSO).
std::int64_t realtimeMinusMonotonicNs() noexcept;

// Error class bits (values of linux/can/error.h, which is the ABI).
inline constexpr std::uint32_t kErrCrtl = 0x00000004u;       // CAN_ERR_CRTL, details in data[1]
inline constexpr std::uint32_t kErrBusOff = 0x00000040u;     // CAN_ERR_BUSOFF
inline constexpr std::uint32_t kErrRestarted = 0x00000100u;  // CAN_ERR_RESTARTED
inline constexpr std::uint8_t kErrCrtlRxWarning = 0x04, kErrCrtlTxWarning = 0x08;
inline constexpr std::uint8_t kErrCrtlRxPassive = 0x10, kErrCrtlTxPassive = 0x20;
inline constexpr std::uint8_t kErrCrtlActive = 0x40;
inline constexpr std::uint8_t kErrFrameLength = 8;  // CAN_ERR_DLC

}  // namespace bimanual::hal::can
