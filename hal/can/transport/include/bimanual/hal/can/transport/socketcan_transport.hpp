// SocketCAN raw transport: PF_CAN/SOCK_RAW/CAN_RAW, CAN FD frames enabled, non-blocking, kernel
// receive time stamps (SO_TIMESTAMPNS), kernel drop counter (SO_RXQ_OVFL), error frames enabled
// (CAN_RAW_ERR_FILTER: controller problems, bus-off, restarts) and receive filters in the kernel
// so that babble on foreign identifiers never reaches user space.
//
// open()/close() are for init; send()/receive() are single non-blocking system calls with
// preallocated buffers (no allocation, no locks).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "bimanual/hal/can/transport/transport.hpp"

namespace bimanual::hal::can {

struct SocketCanConfig {
  char interface[16] = "vcan0";  // IFNAMSIZ
  // Identifiers to receive (exact 11-bit match); none = receive everything.
  std::array<std::uint32_t, 16> filter_ids{};
  std::size_t filter_count = 0;
  bool receive_errors = true;  // CAN_RAW_ERR_FILTER = CAN_ERR_MASK
  bool receive_own = false;    // CAN_RAW_RECV_OWN_MSGS
  int rcvbuf_bytes = 0;        // SO_RCVBUF, 0 = kernel default
};

class SocketCanTransport final : public CanTransport {
 public:
  SocketCanTransport() = default;
  ~SocketCanTransport() override;
  SocketCanTransport(const SocketCanTransport&) = delete;
  SocketCanTransport& operator=(const SocketCanTransport&) = delete;

  // Init only. Fails with kCommunication naming the step (e.g. "socket(PF_CAN): address family
  // not supported" on a kernel without AF_CAN), errno in lastErrno().
  Status open(const SocketCanConfig& config);
  void close() noexcept;
  bool isOpen() const noexcept { return fd_ >= 0; }
  int fd() const noexcept { return fd_; }
  int lastErrno() const noexcept { return last_errno_; }
  // Blocks up to timeout_ms for readability (init / tools only; the RT loop never waits).
  bool waitReadable(int timeout_ms) const noexcept;

  Status send(const CanFrame& frame) noexcept override;
  RxResult receive(CanFrame& out) noexcept override;
  BusState busState() const noexcept override { return bus_state_; }
  void clearBusState() noexcept override { bus_state_ = BusState::kActive; }
  const TransportCounters& counters() const noexcept override { return counters_; }

 private:
  int fd_ = -1;
  int last_errno_ = 0;
  BusState bus_state_ = BusState::kActive;
  TransportCounters counters_{};
  std::uint32_t last_overflow_ = 0;
  alignas(8) std::array<unsigned char, 128> control_{};  // cmsg buffer: timestamp + overflow
};

}  // namespace bimanual::hal::can
