#include "bimanual/hal/can/transport/socketcan_transport.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

#ifndef SO_RXQ_OVFL
#define SO_RXQ_OVFL 40
#endif

namespace bimanual::hal::can {

static_assert(CAN_ERR_BUSOFF == kErrBusOff && CAN_ERR_CRTL == kErrCrtl &&
                  CAN_ERR_RESTARTED == kErrRestarted && CAN_ERR_DLC == kErrFrameLength,
              "error class numbers must match linux/can/error.h");

static_assert(sizeof(SocketCanConfig::interface) == IFNAMSIZ, "interface name buffer is IFNAMSIZ");

SocketCanTransport::~SocketCanTransport() { close(); }

void SocketCanTransport::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

Status SocketCanTransport::open(const SocketCanConfig& config) {
  close();
  auto fail = [this](const char* what) {
    last_errno_ = errno;
    close();
    return Status{StatusCode::kCommunication, what};
  };
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) return fail("socketcan: socket(PF_CAN, SOCK_RAW, CAN_RAW) failed (no AF_CAN?)");

  const int on = 1;
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) != 0)
    return fail("socketcan: CAN_RAW_FD_FRAMES not supported");
  if (::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0)
    return fail("socketcan: SO_TIMESTAMPNS failed");
  (void)::setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on);  // optional: drop counter
  const can_err_mask_t err_mask = config.receive_errors ? CAN_ERR_MASK : 0;
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0)
    return fail("socketcan: CAN_RAW_ERR_FILTER failed");
  const int own = config.receive_own ? 1 : 0;
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof own) != 0)
    return fail("socketcan: CAN_RAW_RECV_OWN_MSGS failed");
  if (config.filter_count > 0) {
    std::array<can_filter, 16> filters{};
    const std::size_t n =
        config.filter_count < filters.size() ? config.filter_count : filters.size();
    for (std::size_t i = 0; i < n; ++i) {
      filters[i].can_id = config.filter_ids[i] & CAN_SFF_MASK;
      filters[i].can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
    }
    if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                     static_cast<socklen_t>(n * sizeof(can_filter))) != 0)
      return fail("socketcan: CAN_RAW_FILTER failed");
  }
  if (config.rcvbuf_bytes > 0)
    (void)::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &config.rcvbuf_bytes,
                       sizeof config.rcvbuf_bytes);

  ifreq ifr{};
  std::memcpy(ifr.ifr_name, config.interface, IFNAMSIZ - 1);
  if (::ioctl(fd_, SIOCGIFINDEX, &ifr) != 0) return fail("socketcan: no such CAN interface");
  int mtu_probe = 0;
  {
    ifreq mtu{};
    std::memcpy(mtu.ifr_name, config.interface, IFNAMSIZ - 1);
    if (::ioctl(fd_, SIOCGIFMTU, &mtu) == 0) mtu_probe = mtu.ifr_mtu;
  }
  if (mtu_probe != 0 && mtu_probe < static_cast<int>(CANFD_MTU)) {
    errno = EINVAL;
    return fail("socketcan: interface is not CAN FD capable (MTU < 72; ip link set <if> mtu 72)");
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0)
    return fail("socketcan: bind failed");
  bus_state_ = BusState::kActive;
  counters_ = {};
  last_overflow_ = 0;
  return Status::Ok();
}

bool SocketCanTransport::waitReadable(int timeout_ms) const noexcept {
  if (fd_ < 0) return false;
  pollfd p{fd_, POLLIN, 0};
  return ::poll(&p, 1, timeout_ms) > 0 && (p.revents & POLLIN) != 0;
}

Status SocketCanTransport::send(const CanFrame& frame) noexcept {
  if (fd_ < 0) return Status{StatusCode::kInvalidState, "socketcan: not open"};
  canfd_frame f{};
  f.can_id = frame.id & ((frame.flags & kFlagExtended) != 0 ? CAN_EFF_MASK : CAN_SFF_MASK);
  if ((frame.flags & kFlagExtended) != 0) f.can_id |= CAN_EFF_FLAG;
  if ((frame.flags & kFlagError) != 0) f.can_id = (frame.id & CAN_ERR_MASK) | CAN_ERR_FLAG;
  if ((frame.flags & kFlagRtr) != 0) f.can_id |= CAN_RTR_FLAG;
  const bool fd = frame.fd() && !frame.error();
  const std::uint8_t max_len = fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN;
  if (frame.len > max_len) return Status{StatusCode::kInvalidArgument, "socketcan: frame too long"};
  f.len = frame.len;
  if (fd) {
    if ((frame.flags & kFlagBrs) != 0) f.flags |= CANFD_BRS;
    if ((frame.flags & kFlagEsi) != 0) f.flags |= CANFD_ESI;
  }
  std::memcpy(f.data, frame.data.data(), frame.len);
  const std::size_t size = fd ? CANFD_MTU : CAN_MTU;
  const ssize_t n = ::send(fd_, &f, size, MSG_DONTWAIT);
  if (n != static_cast<ssize_t>(size)) {
    last_errno_ = errno;
    ++counters_.tx_dropped;
    return Status{StatusCode::kCommunication, last_errno_ == ENOBUFS || last_errno_ == EAGAIN
                                                  ? "socketcan: tx queue full"
                                                  : "socketcan: send failed"};
  }
  ++counters_.tx_frames;
  return Status::Ok();
}

RxResult SocketCanTransport::receive(CanFrame& out) noexcept {
  if (fd_ < 0) return RxResult::kFailed;
  canfd_frame f{};
  iovec iov{&f, sizeof f};
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control_.data();
  msg.msg_controllen = control_.size();
  const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return RxResult::kEmpty;
    last_errno_ = errno;
    return RxResult::kFailed;
  }
  if (n != static_cast<ssize_t>(CAN_MTU) && n != static_cast<ssize_t>(CANFD_MTU)) {
    last_errno_ = EPROTO;
    return RxResult::kFailed;
  }
  out = CanFrame{};
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SO_TIMESTAMPNS) {
      timespec ts{};
      std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
      // The kernel stamps CLOCK_REALTIME; the HAL speaks CLOCK_MONOTONIC.
      out.timestamp_ns = static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec -
                         realtimeMinusMonotonicNs();
    } else if (c->cmsg_type == SO_RXQ_OVFL) {
      std::uint32_t dropped = 0;
      std::memcpy(&dropped, CMSG_DATA(c), sizeof dropped);
      counters_.rx_overflows += static_cast<std::uint32_t>(dropped - last_overflow_);
      last_overflow_ = dropped;
    }
  }
  const bool fd = n == static_cast<ssize_t>(CANFD_MTU);
  out.len =
      f.len > (fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN) ? (fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN) : f.len;
  std::memcpy(out.data.data(), f.data, out.len);
  if ((f.can_id & CAN_ERR_FLAG) != 0) {
    out.id = f.can_id & CAN_ERR_MASK;
    out.flags = kFlagError;
    ++counters_.rx_error_frames;
    const BusState before = bus_state_;
    bus_state_ = busStateFromErrorFrame(out, bus_state_);
    if (bus_state_ == BusState::kBusOff && before != BusState::kBusOff) ++counters_.bus_off_events;
    return RxResult::kError;
  }
  if ((f.can_id & CAN_EFF_FLAG) != 0) {
    out.id = f.can_id & CAN_EFF_MASK;
    out.flags |= kFlagExtended;
  } else {
    out.id = f.can_id & CAN_SFF_MASK;
  }
  if ((f.can_id & CAN_RTR_FLAG) != 0) out.flags |= kFlagRtr;
  if (fd) {
    out.flags |= kFlagFd;
    if ((f.flags & CANFD_BRS) != 0) out.flags |= kFlagBrs;
    if ((f.flags & CANFD_ESI) != 0) out.flags |= kFlagEsi;
  }
  ++counters_.rx_frames;
  return RxResult::kFrame;
}

}  // namespace bimanual::hal::can
