// The console's side of DDS: readers of the controller's telemetry and command verdicts, and the
// command writer (the same topics and QoS as bimanual_record and bimanual_teleop).
#pragma once

#include <functional>
#include <string>

#include "bimanual/firmware/loop/commands.hpp"
#include "bimanual/firmware/telemetry/telemetry_dds.hpp"
#include "bimanual/hal/haptic.hpp"
#include "bimanual/host_tools/console/scene.hpp"

namespace bimanual::console {

class Bridge {
 public:
  // Init-time: throws std::runtime_error naming the failing DDS call.
  explicit Bridge(const firmware::DdsOptions& options);
  ~Bridge();
  Bridge(const Bridge&) = delete;
  Bridge& operator=(const Bridge&) = delete;

  // Takes every sample that arrived since the last call into `s` (latest wins; events appended).
  void poll(Snapshot& s);
  // Writes the command; false (and `error` in words) when DDS refuses it.
  bool send(const firmware::Command& c, std::string& error);
  // Writes one remote device state (hand 0 left, 1 right) for the controller's RemoteHaptic.
  bool sendDevice(const hal::HapticState& state, int hand, std::string& error);
  // Calls f for each command verdict that arrived since the last call.
  void verdicts(const std::function<void(const bimanual_msgs_msg_dds__CommandStatus_&)>& f);

  std::uint32_t domainId() const noexcept { return participant_.domainId(); }
  const std::string& configSource() const noexcept { return participant_.configSource(); }
  const std::string& securitySource() const noexcept { return participant_.securitySource(); }

 private:
  firmware::DdsParticipant participant_;
  dds_entity_t arm_ = 0, object_ = 0, seiko_ = 0, loop_ = 0, events_ = 0, status_ = 0;
  dds_entity_t command_writer_ = 0, device_writer_ = 0, feedback_ = 0;
};

}  // namespace bimanual::console
