// libFuzzer target for the remote haptic devices' door: raw rt/bimanual/remote_device samples
// (every field of bimanual_msgs RemoteDevice_, any bytes), judged as RemoteDeviceLink judges them
// (the hand, then sampleProblem), queued to the RemoteHaptic of that hand and read by the loop's
// side. Input: records of 4 bytes (time since the previous sample, ns) and sizeof(RemoteDevice_)
// bytes.
// Properties: nothing crashes; a sample the link takes converts to a state that passes
// remoteStateProblem; what the loop reads from either device is finite, a rotation, inside the
// workspace, whatever arrived.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "bimanual/firmware/telemetry/remote_device_msg.hpp"
#include "fuzz_property.hpp"

namespace fw = bimanual::firmware;
namespace fz = bimanual::test::fuzz;
namespace hal = bimanual::hal;

namespace {

void checkRead(fw::RemoteHaptic& device, const hal::HapticLimits& limits) {
  hal::HapticState s;
  fz::require(device.read(s).ok(), "a running remote device reads");
  fz::require(fw::remoteStateProblem(s, limits) == nullptr,
              "what the loop reads is finite, a rotation, inside the workspace",
              fw::remoteStateProblem(s, limits) ? fw::remoteStateProblem(s, limits) : "");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  constexpr std::size_t kRecord = 4 + sizeof(fw::RemoteDeviceMsg);
  const fw::RemoteHapticConfig config;
  fw::RemoteHaptic left(0, config), right(1, config);
  fw::RemoteHaptic* devices[2] = {&left, &right};
  for (fw::RemoteHaptic* d : devices) {
    fz::require(d->open().ok() && d->configure().ok() && d->start().ok(), "the devices start");
  }
  std::int64_t now = 1'000'000'000;
  for (std::size_t at = 0; at + kRecord <= size; at += kRecord) {
    std::uint32_t dt = 0;
    std::memcpy(&dt, data + at, 4);
    now += dt;
    fw::RemoteDeviceMsg m;
    std::memcpy(&m, data + at + 4, sizeof m);
    if (m.hand < 2 && fw::sampleProblem(m, config.limits) == nullptr) {
      const hal::HapticState s = fw::stateOf(m);
      fz::require(fw::remoteStateProblem(s, config.limits) == nullptr,
                  "a sample the link takes converts to a valid state");
      (void)devices[m.hand]->post(s, now);
    }
    for (fw::RemoteHaptic* d : devices) checkRead(*d, config.limits);
  }
  return 0;
}
