// A CAN (FD) frame as the codecs and transports exchange it: fixed size, trivially copyable,
// independent of <linux/can.h> so the codecs stay pure and portable.
#pragma once

#include <array>
#include <cstdint>

namespace bimanual::hal::can {

inline constexpr std::uint8_t kMaxFdPayload = 64;

// Frame flags (ours; the SocketCAN transport maps them to CANFD_BRS/CANFD_ESI/CAN_*_FLAG).
enum FrameFlags : std::uint8_t {
  kFlagFd = 1u << 0,        // CAN FD frame (FDF); required for every protocol message
  kFlagBrs = 1u << 1,       // bit rate switch: data phase at the data bit rate
  kFlagEsi = 1u << 2,       // error state indicator (sender is error passive)
  kFlagExtended = 1u << 3,  // 29-bit identifier
  kFlagError = 1u << 4,     // an error frame (id holds the CAN_ERR_* class bits, data the details)
  kFlagRtr = 1u << 5,       // remote request (classic CAN only; never used by the protocol)
};

struct CanFrame {
  std::uint32_t id = 0;  // 11- or 29-bit identifier, without flag bits
  std::uint8_t len = 0;  // payload bytes (0..8 classic, 0..64 FD)
  std::uint8_t flags = 0;
  std::array<std::uint8_t, kMaxFdPayload> data{};
  // Receive time stamp in ns on CLOCK_MONOTONIC: the kernel's SO_TIMESTAMPNS stamp converted by
  // the SocketCAN transport, the bus clock on the loopback; 0 when unknown. Ignored on send.
  std::int64_t timestamp_ns = 0;

  constexpr bool fd() const noexcept { return (flags & kFlagFd) != 0; }
  constexpr bool error() const noexcept { return (flags & kFlagError) != 0; }
};

// Valid CAN FD payload sizes; a DLC code maps to one of these.
constexpr bool isValidFdLength(unsigned len) noexcept {
  return len <= 8 || len == 12 || len == 16 || len == 20 || len == 24 || len == 32 || len == 48 ||
         len == 64;
}

}  // namespace bimanual::hal::can
