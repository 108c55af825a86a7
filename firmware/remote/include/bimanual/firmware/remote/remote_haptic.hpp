// RemoteHaptic: hal::HapticInterface on a haptic device that is not on this computer (the
// operator console's 6-DoF handle, or a Sigma.7 at the remote station), whose states arrive from
// another thread (the DDS link, firmware/telemetry's RemoteDeviceLink) and whose force commands go
// back through it. The controller sees it exactly like a local Sigma.7: the operator mapping
// (eq. 6), the clutch and the force feedback are the same.
//
// The link is the device here, so this backend watches it (docs/console.md, "Link loss"):
//  - a state older than max_age (receive time on this computer's clock) is a lost link: read()
//    reports the last pose at rest with the clutch held, so the targets freeze where they are and
//    the controller holds the adapted pose (no motion on stale input);
//  - when states arrive again, the clutch stays held until the operator presses and releases it
//    (re-engages): nothing moves towards a stale or far target by itself;
//  - the first contact re-anchors for one cycle (clutch held) and then goes live.
// read() yields a fresh sample every cycle (the link's health is this backend's job, not the
// loop's stale-state check), so a lost operator holds instead of faulting the arms.
//
// Threads: exactly one link thread calls post() and takeFeedback(); the loop thread calls read()
// and write(). Both directions are SPSC rings allocated in the constructor.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>

#include "bimanual/firmware/loop/spsc_ring.hpp"
#include "bimanual/hal/haptic.hpp"

namespace bimanual::firmware {

enum class RemoteLink : std::uint8_t {
  kWaiting = 0,  // no state received yet
  kLive,         // states arrive and drive the robot
  kLost,         // the newest state is older than max_age: holding
  kReengage,     // states arrive again: holding until the clutch is pressed and released
};
const char* toString(RemoteLink link) noexcept;  // "waiting", "live", "lost", "re-engage clutch"

struct RemoteHapticConfig {
  double max_age = 0.1;        // s, a state older than this is a lost link
  int feedback_every = 5;      // loop cycles per feedback sample to the link (200 Hz at 1 kHz)
  hal::HapticLimits limits{};  // the station's device (default: CHAI3D's Sigma.7 values)
};

// What the controller sends back, every feedback_every cycles (plain values: it crosses threads
// in an SpscRing).
struct RemoteFeedback {
  std::array<double, 3> force_D{}, torque_D{};  // N, N*m on the operator's hand; 0 when off
  bool enabled = false;
  RemoteLink link = RemoteLink::kWaiting;
  std::uint64_t state_sequence = 0;  // the sender's sequence of the newest state used
  std::int64_t stamp_ns = 0;         // hal::monotonicNs() of the write
};

// Why a received state is refused (nullptr: acceptable): non-finite values, a rotation that is
// not one, a handle outside the workspace sphere (with 10 % margin) or a gripper out of range.
const char* remoteStateProblem(const hal::HapticState& s, const hal::HapticLimits& limits) noexcept;

class RemoteHaptic final : public hal::HapticInterface {
 public:
  // Init-time. device: 0 left, 1 right. Throws std::invalid_argument for a config out of range.
  RemoteHaptic(int device, const RemoteHapticConfig& config);

  hal::Status open() override;
  hal::Status configure() override;
  hal::Status start() override;
  hal::Status stop() override;

  hal::Status read(hal::HapticState& state) noexcept override;
  hal::Status write(const hal::HapticCommand& command) noexcept override;
  hal::Status reset() noexcept override;

  hal::Lifecycle lifecycle() const noexcept override { return life_.state(); }
  const hal::HapticLimits& limits() const noexcept override { return config_.limits; }
  const char* name() const noexcept override {
    return device_ == 0 ? "remote_haptic_left" : "remote_haptic_right";
  }

  // --- the link thread ---
  // Queues a received state (already checked with remoteStateProblem; state.sequence is the
  // sender's and must increase, received_ns is hal::monotonicNs() when the link took it); false
  // when the loop has not taken the previous ones (counted as a drop).
  bool post(const hal::HapticState& state, std::int64_t received_ns) noexcept;
  bool takeFeedback(RemoteFeedback& out) noexcept { return out_.tryPop(out); }

  // --- any thread ---
  RemoteLink link() const noexcept { return link_.load(std::memory_order_relaxed); }
  std::uint64_t linkLosses() const noexcept { return losses_.load(std::memory_order_relaxed); }
  std::uint64_t drops() const noexcept { return in_.drops(); }

 private:
  // A device state as plain values (Eigen types are not trivially copyable).
  struct Sample {
    std::array<double, 3> position{}, linear_velocity{}, angular_velocity{};
    std::array<double, 9> rotation{};  // column-major R_D_handle
    double gripper_angle = 0.0, gripper_angular_velocity = 0.0;
    std::uint32_t buttons = 0;
    std::uint64_t sequence = 0;
    std::int64_t received_ns = 0;
  };
  static hal::HapticState stateOf(const Sample& s) noexcept;
  void takeNewest() noexcept;
  void updateLink(std::int64_t now_ns) noexcept;
  void setLink(RemoteLink link) noexcept;

  int device_;
  RemoteHapticConfig config_;
  std::int64_t max_age_ns_;
  hal::LifecycleTracker life_;
  SpscRing<Sample> in_;
  SpscRing<RemoteFeedback> out_;
  Sample newest_{};
  bool have_sample_ = false;
  bool fresh_since_loss_ = false;  // a state newer than the loss has arrived
  bool clutch_pressed_ = false;    // re-engage: the clutch was seen pressed
  bool anchor_cycle_ = false;      // first contact: one cycle with the clutch held
  bool enabled_ = false;
  std::uint64_t sequence_ = 0;
  std::uint64_t writes_ = 0;
  std::atomic<RemoteLink> link_{RemoteLink::kWaiting};
  std::atomic<std::uint64_t> losses_{0};
};

}  // namespace bimanual::firmware
