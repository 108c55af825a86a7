#include "bimanual/hal/can/transport/socketcan_hub.hpp"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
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

struct SocketCanHub::Buffers {
  std::array<canfd_frame, kBatch> rx{}, tx{};
  std::array<iovec, kBatch> rx_iov{}, tx_iov{};
  std::array<sockaddr_can, kBatch> rx_addr{}, tx_addr{};
  std::array<mmsghdr, kBatch> rx_msg{}, tx_msg{};
  std::array<std::array<unsigned char, 128>, kBatch> control{};
  std::array<HubPort*, kBatch> tx_port{};
};

namespace {

void toKernel(const CanFrame& frame, canfd_frame& f) noexcept {
  f = canfd_frame{};
  f.can_id = frame.id & ((frame.flags & kFlagExtended) != 0 ? CAN_EFF_MASK : CAN_SFF_MASK);
  if ((frame.flags & kFlagExtended) != 0) f.can_id |= CAN_EFF_FLAG;
  if ((frame.flags & kFlagRtr) != 0) f.can_id |= CAN_RTR_FLAG;
  f.len = frame.len;
  if ((frame.flags & kFlagBrs) != 0) f.flags |= CANFD_BRS;
  if ((frame.flags & kFlagEsi) != 0) f.flags |= CANFD_ESI;
  std::memcpy(f.data, frame.data.data(), frame.len);
}

void fromKernel(const canfd_frame& f, bool fd, CanFrame& out) noexcept {
  out = CanFrame{};
  const std::uint8_t max_len = fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN;
  out.len = f.len > max_len ? max_len : f.len;
  std::memcpy(out.data.data(), f.data, out.len);
  if ((f.can_id & CAN_ERR_FLAG) != 0) {
    out.id = f.can_id & CAN_ERR_MASK;
    out.flags = kFlagError;
    return;
  }
  const bool ext = (f.can_id & CAN_EFF_FLAG) != 0;
  out.id = f.can_id & (ext ? CAN_EFF_MASK : CAN_SFF_MASK);
  if (ext) out.flags |= kFlagExtended;
  if ((f.can_id & CAN_RTR_FLAG) != 0) out.flags |= kFlagRtr;
  if (fd) {
    out.flags |= kFlagFd;
    if ((f.flags & CANFD_BRS) != 0) out.flags |= kFlagBrs;
    if ((f.flags & CANFD_ESI) != 0) out.flags |= kFlagEsi;
  }
}

}  // namespace

// ------------------------------------------------------------------ port
bool HubPort::accepts(std::uint32_t id) const noexcept {
  for (std::size_t i = 0; i < id_count_; ++i)
    if (ids_[i] == id) return true;
  return false;
}

void HubPort::push(const CanFrame& f) noexcept {
  if (count_ == kRing) {  // the driver fell behind: drop the oldest, as a full socket would
    head_ = (head_ + 1) % kRing;
    --count_;
    ++counters_.rx_overflows;
  }
  ring_[(head_ + count_) % kRing] = f;
  ++count_;
}

Status HubPort::send(const CanFrame& frame) noexcept {
  if (hub_ == nullptr) return Status{StatusCode::kInvalidState, "socketcan hub: port not open"};
  return hub_->queue(*this, frame);
}

RxResult HubPort::receive(CanFrame& out) noexcept {
  if (hub_ == nullptr || hub_->fd_ < 0) return RxResult::kFailed;
  if (count_ == 0 && !hub_->refill()) return RxResult::kFailed;
  if (count_ == 0) return RxResult::kEmpty;
  out = ring_[head_];
  head_ = (head_ + 1) % kRing;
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

// ------------------------------------------------------------------ hub
SocketCanHub::SocketCanHub() : buf_(new Buffers) {}

SocketCanHub::~SocketCanHub() {
  if (fd_ >= 0) ::close(fd_);
  delete buf_;
}

Status SocketCanHub::open(bool receive_errors) {
  auto fail = [this](const char* what) {
    last_errno_ = errno;
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    return Status{StatusCode::kCommunication, what};
  };
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) return fail("socketcan hub: socket(PF_CAN, SOCK_RAW, CAN_RAW) failed (no AF_CAN?)");
  const int on = 1;
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) != 0)
    return fail("socketcan hub: CAN_RAW_FD_FRAMES not supported");
  if (::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0)
    return fail("socketcan hub: SO_TIMESTAMPNS failed");
  (void)::setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on);
  const can_err_mask_t err_mask = receive_errors ? CAN_ERR_MASK : 0;
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0)
    return fail("socketcan hub: CAN_RAW_ERR_FILTER failed");
  if (applyFilters().code() != StatusCode::kOk) return fail("socketcan hub: CAN_RAW_FILTER failed");
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = 0;  // every CAN interface
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0)
    return fail("socketcan hub: bind failed");
  rt_minus_mono_ns_ = realtimeMinusMonotonicNs();
  for (int i = 0; i < kBatch; ++i) {
    buf_->rx_iov[i] = {&buf_->rx[i], sizeof(canfd_frame)};
    buf_->tx_iov[i] = {&buf_->tx[i], CANFD_MTU};
  }
  return Status::Ok();
}

Status SocketCanHub::applyFilters() noexcept {
  std::array<can_filter, kMaxPorts * 4> filters{};
  std::size_t n = 0;
  for (int p = 0; p < port_count_; ++p) {
    for (std::size_t i = 0; i < ports_[p].id_count_; ++i) {
      filters[n].can_id = ports_[p].ids_[i] & CAN_SFF_MASK;
      filters[n].can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
      ++n;
    }
  }
  // No port yet: admit nothing but error frames (an empty filter list does that).
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, n > 0 ? filters.data() : nullptr,
                   static_cast<socklen_t>(n * sizeof(can_filter))) != 0)
    return Status{StatusCode::kCommunication, "socketcan hub: CAN_RAW_FILTER failed"};
  return Status::Ok();
}

HubPort* SocketCanHub::addPort(const char* ifname, const std::uint32_t* ids, std::size_t id_count,
                               Status* error) {
  auto fail = [&](const char* what) -> HubPort* {
    last_errno_ = errno;
    *error = Status{StatusCode::kCommunication, what};
    return nullptr;
  };
  if (fd_ < 0) return fail("socketcan hub: not open");
  if (port_count_ == kMaxPorts || id_count == 0 || id_count > 4)
    return fail("socketcan hub: too many ports, or 1..4 identifiers per port");
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, ifname, IFNAMSIZ - 1);
  if (::ioctl(fd_, SIOCGIFINDEX, &ifr) != 0) return fail("socketcan hub: no such CAN interface");
  const int ifindex = ifr.ifr_ifindex;
  if (::ioctl(fd_, SIOCGIFMTU, &ifr) == 0 && ifr.ifr_mtu < static_cast<int>(CANFD_MTU)) {
    errno = EINVAL;
    return fail(
        "socketcan hub: interface is not CAN FD capable (MTU < 72; ip link set <if> mtu 72)");
  }
  HubPort& p = ports_[port_count_++];
  p.hub_ = this;
  p.ifindex_ = ifindex;
  std::strncpy(p.name_, ifname, sizeof p.name_ - 1);
  for (std::size_t i = 0; i < id_count; ++i) p.ids_[i] = ids[i];
  p.id_count_ = id_count;
  if (Status s = applyFilters(); !s.ok()) {
    --port_count_;
    return fail(s.reason());
  }
  *error = Status::Ok();
  return &p;
}

void SocketCanHub::route(const CanFrame& f, int ifindex) noexcept {
  bool used = false;
  for (int p = 0; p < port_count_; ++p) {
    HubPort& port = ports_[p];
    if (port.ifindex_ != ifindex) continue;
    if (f.error() || port.accepts(f.id)) {  // error frames concern every device on that bus
      port.push(f);
      used = true;
    }
  }
  if (!used) ++foreign_;
}

int SocketCanHub::receiveAll() noexcept {
  if (fd_ < 0) return 0;
  polled_ = true;
  int total = 0;
  for (int round = 0; round < 4; ++round) {
    for (int i = 0; i < kBatch; ++i) {
      msghdr& h = buf_->rx_msg[i].msg_hdr;
      h = msghdr{};
      h.msg_name = &buf_->rx_addr[i];
      h.msg_namelen = sizeof(sockaddr_can);
      h.msg_iov = &buf_->rx_iov[i];
      h.msg_iovlen = 1;
      h.msg_control = buf_->control[i].data();
      h.msg_controllen = buf_->control[i].size();
    }
    ++syscalls_;
    const int n = ::recvmmsg(fd_, buf_->rx_msg.data(), kBatch, MSG_DONTWAIT, nullptr);
    if (n <= 0) break;
    if (++frames_since_offset_ > 1000) {  // the realtime clock may be slewed: refresh now and then
      rt_minus_mono_ns_ = realtimeMinusMonotonicNs();
      frames_since_offset_ = 0;
    }
    for (int i = 0; i < n; ++i) {
      const unsigned len = buf_->rx_msg[i].msg_len;
      if (len != CAN_MTU && len != CANFD_MTU) continue;
      CanFrame f;
      fromKernel(buf_->rx[i], len == CANFD_MTU, f);
      msghdr& h = buf_->rx_msg[i].msg_hdr;
      for (cmsghdr* c = CMSG_FIRSTHDR(&h); c != nullptr; c = CMSG_NXTHDR(&h, c)) {
        if (c->cmsg_level != SOL_SOCKET) continue;
        if (c->cmsg_type == SO_TIMESTAMPNS) {
          timespec ts{};
          std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
          f.timestamp_ns =
              static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec - rt_minus_mono_ns_;
        } else if (c->cmsg_type == SO_RXQ_OVFL) {
          std::uint32_t dropped = 0;
          std::memcpy(&dropped, CMSG_DATA(c), sizeof dropped);
          const std::uint32_t lost = dropped - last_overflow_;
          last_overflow_ = dropped;
          for (int p = 0; p < port_count_; ++p) ports_[p].counters_.rx_overflows += lost;
        }
      }
      route(f, buf_->rx_addr[i].can_ifindex);
      ++total;
    }
    if (n < kBatch) break;  // a short batch: the socket was empty
  }
  return total;
}

bool SocketCanHub::refill() noexcept {
  if (batching_ && polled_) return true;
  (void)receiveAll();
  return true;
}

Status SocketCanHub::queue(HubPort& port, const CanFrame& frame) noexcept {
  if (fd_ < 0) return Status{StatusCode::kInvalidState, "socketcan hub: not open"};
  if (!frame.fd() || frame.error() || frame.len > CANFD_MAX_DLEN)
    return Status{StatusCode::kInvalidArgument, "socketcan hub: only CAN FD data frames"};
  if (queued_ == kBatch) {
    if (Status s = flush(); !s.ok()) return s;
  }
  const int i = queued_++;
  toKernel(frame, buf_->tx[i]);
  buf_->tx_addr[i] = sockaddr_can{};
  buf_->tx_addr[i].can_family = AF_CAN;
  buf_->tx_addr[i].can_ifindex = port.ifindex_;
  buf_->tx_port[i] = &port;
  return batching_ ? Status::Ok() : flush();
}

Status SocketCanHub::flush() noexcept {
  polled_ = false;
  if (queued_ == 0) return Status::Ok();
  for (int i = 0; i < queued_; ++i) {
    msghdr& h = buf_->tx_msg[i].msg_hdr;
    h = msghdr{};
    h.msg_name = &buf_->tx_addr[i];
    h.msg_namelen = sizeof(sockaddr_can);
    h.msg_iov = &buf_->tx_iov[i];
    h.msg_iovlen = 1;
  }
  ++syscalls_;
  const int n = ::sendmmsg(fd_, buf_->tx_msg.data(), static_cast<unsigned>(queued_), MSG_DONTWAIT);
  const int sent = n < 0 ? 0 : n;
  if (n < 0) last_errno_ = errno;
  for (int i = 0; i < queued_; ++i) {
    if (i < sent)
      ++buf_->tx_port[i]->counters_.tx_frames;
    else
      ++buf_->tx_port[i]->counters_.tx_dropped;
  }
  const bool all = sent == queued_;
  queued_ = 0;
  return all ? Status::Ok() : Status{StatusCode::kCommunication, "socketcan hub: send refused"};
}

}  // namespace bimanual::hal::can
