// The DDS side of the remote haptic devices: a non-RT thread takes the operator station's device
// states (rt/bimanual/remote_device) into preallocated buffers, refuses bad ones (counted, the
// last reason kept: remoteStateProblem, an unknown hand) and queues the rest to the RemoteHaptic
// of their hand; it publishes what the loop writes back (rt/bimanual/remote_feedback) at the
// devices' feedback rate. The loop thread never touches DDS: it reads and writes the RemoteHaptic.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "bimanual/firmware/remote/remote_haptic.hpp"
#include "bimanual/firmware/telemetry/telemetry_dds.hpp"

namespace bimanual::firmware {

struct RemoteLinkReport {
  std::uint64_t states_taken = 0, states_refused = 0, queue_drops = 0;
  std::array<std::uint64_t, 2> link_losses{};
  std::string last_refusal;  // in words, empty if none
};

class RemoteDeviceLink {
 public:
  static constexpr std::size_t kTakeBatch = 16;

  // Init-time (throws std::runtime_error naming the failing DDS call). The devices must outlive
  // the link; either may be null (that hand stays local).
  RemoteDeviceLink(const DdsParticipant& participant, std::array<RemoteHaptic*, 2> devices);
  ~RemoteDeviceLink();
  RemoteDeviceLink(const RemoteDeviceLink&) = delete;
  RemoteDeviceLink& operator=(const RemoteDeviceLink&) = delete;

  void start();  // runs poll() every ~2 ms on its own thread until stop()
  void stop();
  // Takes the states that arrived, queues them, publishes pending feedback. One thread only.
  void poll(std::chrono::milliseconds timeout);

  RemoteLinkReport report() const;  // any thread (a short copy under the link's own flag)

 private:
  struct Dds;
  void take(std::int64_t now_ns);
  void publishFeedback();
  void refuse(const char* reason);

  std::array<RemoteHaptic*, 2> devices_;
  std::unique_ptr<Dds> dds_;
  std::atomic<std::uint64_t> taken_{0}, refused_{0};
  std::atomic<const char*> last_refusal_{nullptr};  // static strings only
  std::unique_ptr<ReaderThread> thread_;
};

}  // namespace bimanual::firmware
