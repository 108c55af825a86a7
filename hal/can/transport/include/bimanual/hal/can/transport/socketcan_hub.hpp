// One raw CAN FD socket for several devices on several interfaces: bound to every CAN interface
// (ifindex 0), it receives all their frames in one recvmmsg and sends a cycle's frames in one
// sendmmsg; each device's driver talks to its own HubPort (a CanTransport for one interface and a
// few identifiers). Why: where a system call is expensive (the user-mode Linux HIL guest: ~40 µs
// each, measured), four devices on four sockets cost ~20 calls per 1 kHz cycle and miss it; the
// hub needs two. Same frame rules as SocketCanTransport (CAN FD, kernel filters, error frames,
// SO_TIMESTAMPNS stamps converted to CLOCK_MONOTONIC, SO_RXQ_OVFL drops).
//
// Immediate mode (default, init): a port's send() goes out at once and an empty port's receive()
// reads the socket. Batching mode (the real-time loop): the first empty receive() of a round reads
// the socket once for every port; sends are queued until flush(), which also ends the round.
// send/receive/receiveAll/flush never allocate or block; open/addPort are init-time.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "bimanual/hal/can/transport/transport.hpp"

namespace bimanual::hal::can {

class SocketCanHub;

class HubPort final : public CanTransport {
 public:
  static constexpr std::size_t kRing = 64;  // frames buffered per port (oldest dropped beyond)

  Status send(const CanFrame& frame) noexcept override;
  RxResult receive(CanFrame& out) noexcept override;
  BusState busState() const noexcept override { return bus_state_; }
  void clearBusState() noexcept override { bus_state_ = BusState::kActive; }
  const TransportCounters& counters() const noexcept override { return counters_; }
  std::size_t pending() const noexcept { return count_; }
  const char* interface() const noexcept { return name_; }

 private:
  friend class SocketCanHub;
  bool accepts(std::uint32_t id) const noexcept;
  void push(const CanFrame& f) noexcept;

  SocketCanHub* hub_ = nullptr;
  int ifindex_ = 0;
  char name_[16] = {};
  std::array<std::uint32_t, 4> ids_{};
  std::size_t id_count_ = 0;
  std::array<CanFrame, kRing> ring_{};
  std::size_t head_ = 0, count_ = 0;
  BusState bus_state_ = BusState::kActive;
  TransportCounters counters_{};
};

class SocketCanHub {
 public:
  static constexpr int kMaxPorts = 8;
  static constexpr int kBatch = 32;  // frames per recvmmsg / sendmmsg call

  SocketCanHub();
  ~SocketCanHub();
  SocketCanHub(const SocketCanHub&) = delete;
  SocketCanHub& operator=(const SocketCanHub&) = delete;

  // Init: the socket (CAN FD, timestamps, error frames if `receive_errors`). Fails with
  // kCommunication naming the step, errno in lastErrno().
  Status open(bool receive_errors = true);
  // Init: a port for the frames with identifiers `ids` (up to 4, 11-bit) on `ifname`; the kernel
  // filter admits the union of every port's identifiers. nullptr with `error` set on failure
  // (no such interface, not CAN FD capable, too many ports).
  HubPort* addPort(const char* ifname, const std::uint32_t* ids, std::size_t id_count,
                   Status* error);
  void setBatching(bool batching) noexcept { batching_ = batching; }

  // Reads every pending frame (bounded: 4 batches) and routes it to its port; returns the count.
  // In batching mode, the ports then do not read the socket again before flush().
  int receiveAll() noexcept;
  // Sends the queued frames; ends the receive round. kCommunication if any was refused.
  Status flush() noexcept;

  int fd() const noexcept { return fd_; }
  int lastErrno() const noexcept { return last_errno_; }
  std::uint64_t foreignFrames() const noexcept { return foreign_; }
  std::uint64_t systemCalls() const noexcept { return syscalls_; }

 private:
  friend class HubPort;
  struct Buffers;
  Status queue(HubPort& port, const CanFrame& frame) noexcept;
  bool refill() noexcept;  // batching: at most one receiveAll per round
  void route(const CanFrame& f, int ifindex) noexcept;
  Status applyFilters() noexcept;

  int fd_ = -1;
  int last_errno_ = 0;
  bool batching_ = false;
  bool polled_ = false;
  std::array<HubPort, kMaxPorts> ports_{};
  int port_count_ = 0;
  Buffers* buf_ = nullptr;  // kernel-side message arrays (allocated in the constructor)
  int queued_ = 0;
  std::uint64_t foreign_ = 0, syscalls_ = 0, frames_since_offset_ = 0;
  std::int64_t rt_minus_mono_ns_ = 0;
  std::uint32_t last_overflow_ = 0;
};

}  // namespace bimanual::hal::can
