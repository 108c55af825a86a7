// libFuzzer target for the operator console's WebSocket door: the text messages a page sends
// (docs/console.md, "Messages"), parsed by PageProtocol as bimanual_console parses them. The input
// is one or more messages separated by newlines, 2 ms apart on the console's clock.
// Properties: parsing never crashes or throws; a message it accepts as a command passes the
// controller's CommandValidator content check; an accepted device state passes the controller's
// link check (remoteStateProblem); a refused message has a reason in words; the counters add up.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "bimanual/firmware/remote/remote_haptic.hpp"
#include "bimanual/host_tools/console/page_protocol.hpp"
#include "fuzz_property.hpp"

namespace console = bimanual::console;
namespace fw = bimanual::firmware;
namespace fz = bimanual::test::fuzz;

namespace {

void check(const console::PageVerdict& v, const fw::CommandValidator& content) {
  if (v.refusal != console::Refusal::kNone) {
    fz::require(v.reason.size() > 3, "a refusal has a reason in words",
                console::refusalName(v.refusal));
    return;
  }
  if (v.is_device) {
    const char* problem = fw::remoteStateProblem(v.device, bimanual::hal::HapticLimits{});
    fz::require(v.hand == 0 || v.hand == 1, "a device state for the left or right hand");
    fz::require(problem == nullptr, "an accepted device state passes the link's check",
                problem != nullptr ? problem : "");
    return;
  }
  if (v.is_control_request) return;
  const fw::RejectReason r = content.checkContent(v.command);
  fz::require(r == fw::RejectReason::kNone, "an accepted command passes the controller's check",
              fw::rejectReasonText(r));
  fz::require(v.client_id.size() <= 32, "an echoed id of at most 32 characters");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  console::PageProtocol protocol;
  const fw::CommandValidator content;
  std::int64_t now = 1'000'000'000;
  std::uint32_t seq = 0;
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = all.find('\n', start);
    const std::string_view message = all.substr(start, end - start);
    fz::expectAcceptOrError(
        [&] { check(protocol.parse(message, ++seq, now), content); },
        [&](const std::exception& e) { fz::fail("PageProtocol::parse does not throw", e.what()); });
    now += 2'000'000;
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  const console::PageCounters& n = protocol.counters();
  fz::require(n.accepted + n.refusedTotal() == seq, "every message is counted once");
  return 0;
}
