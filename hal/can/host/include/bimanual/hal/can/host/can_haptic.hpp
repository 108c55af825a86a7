// CanHaptic: hal::HapticInterface over the CAN FD protocol for a Sigma.7-like device on its own
// bus. Same robustness rules as CanArm (see can_arm.hpp): one state frame per cycle, sequence and
// CRC checked, kStale on a missing frame, latched fault after max_missing_cycles, bus-off or a
// device fault; only reset() clears it. While latched, write() commands the device's brake.
#pragma once

#include <cstddef>
#include <cstdint>

#include "bimanual/hal/can/host/host_link.hpp"
#include "bimanual/hal/can/codec/link.hpp"
#include "bimanual/hal/can/codec/protocol.hpp"
#include "bimanual/hal/can/transport/socketcan_transport.hpp"
#include "bimanual/hal/can/transport/transport.hpp"
#include "bimanual/hal/haptic.hpp"

namespace bimanual::hal::can {

struct CanHapticConfig {
  std::uint8_t node = 1;
  int max_missing_cycles = 3;
  std::size_t max_frames_per_read = 64;
  int start_timeout_ms = 500;  // as CanArmConfig::start_timeout_ms
  HapticLimits limits{};
  const char* name = "can_haptic";
};

SocketCanConfig hapticHostSocketConfig(const char* ifname, std::uint8_t node);

class CanHaptic final : public HapticInterface {
 public:
  CanHaptic(CanTransport& transport, const CanHapticConfig& config);

  Status open() override;
  Status configure() override;
  Status start() override;
  Status stop() override;

  Status read(HapticState& state) noexcept override;
  Status write(const HapticCommand& command) noexcept override;
  Status reset() noexcept override;

  Lifecycle lifecycle() const noexcept override { return link_.life().state(); }
  const HapticLimits& limits() const noexcept override { return config_.limits; }
  const char* name() const noexcept override { return config_.name; }

  const CanLinkCounters& counters() const noexcept { return link_.counters(); }
  const char* faultReason() const noexcept { return link_.faultReason(); }
  bool faulted() const noexcept { return link_.life().state() == Lifecycle::kFault; }

 private:
  bool drain() noexcept;
  bool handleFrame(const CanFrame& f) noexcept;  // true if it brought a new sample
  Status sendCommand(const HapticCommandMsg& msg) noexcept;
  void forgetStream() noexcept;

  CanHapticConfig config_;
  HostLink link_;
  SequenceGate gate_{};
  HapticState sample_{};
  bool last_clipped_ = false;
};

}  // namespace bimanual::hal::can
