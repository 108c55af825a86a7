// The CAN backend of bimanual_fw (--backend can): both arms and both haptic devices behind the
// CAN FD drivers of hal/can (CanArm, CanHaptic) on SocketCAN, protocol in docs/can_protocol.md.
// Default topology: one device per bus (left arm can0, right arm can1, left haptic can2, right
// haptic can3). Node ids: left 1, right 2 for both kinds, so that all four devices may also share
// one interface (the identifiers of arms and haptic devices differ). The drives do not compensate
// gravity; the controller adds G(q).
//
// All four drivers share one SocketCanHub (one socket bound to every CAN interface): per cycle
// the first read receives every device's state in one recvmmsg and endCycle() sends the four
// commands in one sendmmsg. On hardware this only saves system calls; in the user-mode Linux HIL
// guest, where each costs ~40 µs, it is what lets the 1 kHz loop keep its period.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "bimanual/firmware/loop/control_loop.hpp"
#include "bimanual/firmware/report/run_summary.hpp"
#include "bimanual/hal/can/host/can_arm.hpp"
#include "bimanual/hal/can/host/can_haptic.hpp"
#include "bimanual/hal/can/transport/socketcan_hub.hpp"

namespace bimanual::firmware {

// Device order everywhere (interfaces, counters): left arm, right arm, left haptic, right haptic.
inline constexpr int kCanDevices = 4;
inline constexpr std::array<std::uint8_t, 2> kCanNodes = {1, 2};  // left, right

struct CanBackendOptions {
  std::array<std::string, kCanDevices> interfaces = {"can0", "can1", "can2", "can3"};
  int max_missing_cycles = 3;   // the drivers' fault threshold (docs/can_protocol.md §6)
  int start_timeout_ms = 2000;  // init-time wait for each device's first state
};

// Parses "a,b,c,d" (four names) or "a" (every device on a). Throws std::invalid_argument naming
// what is wrong.
std::array<std::string, kCanDevices> parseCanInterfaces(const std::string& list);

// Per-device link counters for the run summary.
struct CanDeviceReport {
  std::string name, interface;
  unsigned node = 0;
  hal::can::CanLinkCounters link;
  std::string fault_reason;
};

struct CanBackend {
  std::unique_ptr<hal::can::SocketCanHub> hub;
  std::array<hal::can::HubPort*, kCanDevices> ports{};
  std::array<std::unique_ptr<hal::can::CanArm>, 2> arms;
  std::array<std::unique_ptr<hal::can::CanHaptic>, 2> haptics;
  std::array<std::string, kCanDevices> interfaces;
  std::uint64_t flush_failures = 0;

  LoopDevices devices() const;
  // After the loop's cycle (its HAL writes): sends the cycle's commands. Real-time safe.
  void endCycle() noexcept {
    if (!hub->flush().ok()) ++flush_failures;
  }
  std::vector<CanDeviceReport> reports() const;  // shutdown only (allocates)
};

// The devices' link counters as the run summary reports them (shutdown only).
std::vector<CanLinkSummary> canLinkSummaries(const std::vector<CanDeviceReport>& reports);

// Opens the socket, builds and starts the four drivers (each start() waits for its device's
// first answer), then switches the hub to batching for the loop. Throws std::runtime_error
// naming the device and the step that failed.
std::unique_ptr<CanBackend> makeCanBackend(const CanBackendOptions& options);

}  // namespace bimanual::firmware
