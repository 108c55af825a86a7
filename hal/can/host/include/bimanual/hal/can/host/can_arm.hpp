// CanArm: hal::ArmInterface over the CAN FD protocol (docs/can_protocol.md), for a 7-joint
// torque drive on its own bus. The drive does NOT compensate gravity: compensatesGravity() is
// false, so the controller includes G(q) in tau_d.
//
// Per cycle: read() drains the receive queue (bounded), validates every frame (codec), assembles
// the kinematics + dynamics frames of one sequence number into a state sample and keeps the newest;
// write() saturates, encodes and sends one command frame. Robustness:
//  - a corrupt, foreign, duplicate or out-of-order frame is counted and never used;
//  - a read() with no fresh sample returns kStale (last good sample kept); after
//    `max_missing_cycles` consecutive such reads (default 3) a fault is latched;
//  - bus-off, a device fault report or a transport failure latch a fault as well;
//  - while latched, read() returns kFault and write() commands the drive's damped hold; only
//    reset() clears it.
// Lifecycle per lifecycle.hpp. The transport is owned by the caller and must outlive the driver.
#pragma once

#include <cstddef>
#include <cstdint>

#include "bimanual/hal/arm.hpp"
#include "bimanual/hal/can/host/host_link.hpp"
#include "bimanual/hal/can/codec/link.hpp"
#include "bimanual/hal/can/codec/protocol.hpp"
#include "bimanual/hal/can/transport/socketcan_transport.hpp"
#include "bimanual/hal/can/transport/transport.hpp"

namespace bimanual::hal::can {

struct CanArmConfig {
  std::uint8_t node = 1;
  int max_missing_cycles = 3;            // consecutive reads without fresh state before the fault
  std::size_t max_frames_per_read = 64;  // drain budget per read (a babbling node cannot stall us)
  // start() waits up to this long for the drive's first state (0 = do not wait, e.g. for the
  // single-threaded loopback); without an answer start() fails with kNotReady.
  int start_timeout_ms = 500;
  ArmLimits limits = pandaLimits();
  const char* name = "can_arm";  // static storage
};

// Kernel receive filter for the host side of an arm on `ifname` (state frames of `node`).
SocketCanConfig armHostSocketConfig(const char* ifname, std::uint8_t node);

class CanArm final : public ArmInterface {
 public:
  CanArm(CanTransport& transport, const CanArmConfig& config);

  Status open() override;
  Status configure() override;
  Status start() override;
  Status stop() override;

  Status read(ArmState& state) noexcept override;
  Status write(const ArmCommand& command) noexcept override;
  Status reset() noexcept override;

  Lifecycle lifecycle() const noexcept override { return link_.life().state(); }
  bool compensatesGravity() const noexcept override { return false; }
  const ArmLimits& limits() const noexcept override { return config_.limits; }
  const char* name() const noexcept override { return config_.name; }

  const CanLinkCounters& counters() const noexcept { return link_.counters(); }
  const char* faultReason() const noexcept { return link_.faultReason(); }
  bool faulted() const noexcept { return link_.life().state() == Lifecycle::kFault; }
  int missingCycles() const noexcept { return link_.missing(); }

 private:
  bool drain() noexcept;                         // true if a new complete sample was assembled
  bool handleFrame(const CanFrame& f) noexcept;  // true if it completed a new sample
  void completeSample(const CanFrame& stamp_source) noexcept;
  Status sendMode(ArmCommandMode mode) noexcept;
  Status send(ArmCommandMsg& m) noexcept;  // sets m.sequence
  void forgetStream() noexcept;

  CanArmConfig config_;
  HostLink link_;
  ArmStateKinematicsMsg pending_kin_{};
  ArmStateDynamicsMsg pending_dyn_{};
  bool have_kin_ = false, have_dyn_ = false;
  SequenceGate sample_gate_{};
  ArmState sample_{};
  SuccessWindow success_{};
  std::uint8_t last_saturation_ = 0;
};

}  // namespace bimanual::hal::can
