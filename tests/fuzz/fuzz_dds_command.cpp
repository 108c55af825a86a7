// libFuzzer target for the controller's command door: raw rt/bimanual/command samples (every
// field of bimanual_msgs Command_, any bytes), converted as the subscriber converts them (fromMsg)
// and judged by the subscriber's CommandValidator, several per input on a monotonic receive clock.
// Input: 8 bytes of start time, then records of 4 bytes (time since the previous sample, ns) and
// sizeof(Command_) bytes (the sample as DDS hands it over).
// Properties: validation never crashes; an accepted command is one the loop can apply as it is
// (a known kind; finite numbers; a requestable mode; a known hand; a target inside the workspace
// with a unit quaternion; a mode switch or reset maps to a state-machine request); a rejected one
// has a reason with words; the counters add up to the samples judged.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "bimanual/firmware/loop/state_machine.hpp"
#include "bimanual/firmware/telemetry/command_msg.hpp"
#include "fuzz_property.hpp"

namespace fw = bimanual::firmware;
namespace fz = bimanual::test::fuzz;

namespace {

bool insideWorkspace(const fw::Command& c, const fw::CommandLimits& l) {
  for (std::size_t i = 0; i < 3; ++i) {
    if (!(c.position_W[i] >= l.workspace_min_W[i] && c.position_W[i] <= l.workspace_max_W[i])) {
      return false;
    }
  }
  double n2 = 0.0;
  for (const double v : c.orientation_W) n2 += v * v;
  return std::abs(std::sqrt(n2) - 1.0) <= l.quaternion_norm_tolerance;
}

void checkAccepted(const fw::Command& c, const fw::CommandLimits& limits) {
  for (const double v : c.position_W) fz::require(std::isfinite(v), "finite position");
  for (const double v : c.orientation_W) fz::require(std::isfinite(v), "finite orientation");
  const auto kind = static_cast<fw::CommandKind>(c.kind);
  const bool request = kind == fw::CommandKind::kModeSwitch || kind == fw::CommandKind::kReset;
  fz::require(request == fw::toRequest(c).has_value(),
              "exactly the mode switches and resets are state-machine requests");
  switch (kind) {
    case fw::CommandKind::kModeSwitch:
    case fw::CommandKind::kReset:
      return;
    case fw::CommandKind::kHandTarget:
      fz::require(c.hand <= 1, "a hand target names the left or right hand");
      [[fallthrough]];
    case fw::CommandKind::kObjectTarget:
      fz::require(insideWorkspace(c, limits), "a target inside the workspace, unit quaternion");
      return;
    case fw::CommandKind::kCommandModes:
      fz::require(c.hand <= 1 && c.mode <= (fw::kRotationTwist | fw::kTranslationTwist),
                  "command modes for a known hand, known bits");
      return;
  }
  fz::fail("an accepted command has a known kind", std::to_string(c.kind));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  constexpr std::size_t kRecord = 4 + sizeof(fw::CommandMsg);
  if (size < 8) return 0;
  std::uint64_t start = 0;
  std::memcpy(&start, data, 8);
  std::int64_t now = static_cast<std::int64_t>(start >> 2);  // a monotonic clock, < 2^62 ns
  const fw::CommandLimits limits;
  fw::CommandValidator validator(limits);
  std::uint64_t judged = 0;
  for (std::size_t at = 8; at + kRecord <= size; at += kRecord) {
    std::uint32_t dt = 0;
    std::memcpy(&dt, data + at, 4);
    now += dt;
    fw::CommandMsg msg;
    std::memcpy(&msg, data + at + 4, sizeof msg);
    const fw::Command c = fw::fromMsg(msg);
    const fw::RejectReason r = validator.validate(c, now);
    ++judged;
    if (r == fw::RejectReason::kNone) {
      checkAccepted(c, limits);
    } else {
      const auto code = static_cast<std::size_t>(r);
      fz::require(code > 0 && code < fw::kRejectReasonCount, "a known rejection reason");
      const char* text = fw::rejectReasonText(r);
      fz::require(text != nullptr && std::strlen(text) > 3, "a rejection reason in words");
    }
  }
  const fw::CommandCounters& n = validator.counters();
  fz::require(n.accepted + n.rejected == judged, "every sample is counted once");
  return 0;
}
