// What the operator's page may send the console (docs/console.md, "Messages"), parsed into the
// controller's Command vocabulary and checked by the same CommandValidator the controller's
// subscriber uses (content, then rate), so a refusal here is the refusal the controller would give.
// Every refusal is counted by reason; the console keeps serving.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>

#include "bimanual/firmware/loop/commands.hpp"
#include "bimanual/hal/haptic.hpp"

namespace bimanual::console {

// Larger messages are refused before they are parsed.
inline constexpr std::size_t kMaxMessageBytes = 4096;

enum class Refusal : std::uint8_t {
  kNone = 0,
  kTooLarge,   // more than kMaxMessageBytes
  kMalformed,  // not a JSON object
  kUnknownOp,  // "op" missing or not one of mode, reset, target, hand, modes, device, control
  kBadField,   // a field missing, of the wrong type or with an unknown value
  kRejected,   // the command validator refused it (non-finite, out of range, rate)
};
inline constexpr std::size_t kRefusalCount = 6;
const char* refusalName(Refusal r) noexcept;

struct PageVerdict {
  Refusal refusal = Refusal::kNone;
  std::string reason;         // in words, naming the field or the validator's reason
  firmware::Command command;  // valid when refusal == kNone and not a device state
  std::string client_id;      // the page's "id" (echoed with the verdict), if any
  // {"op": "device"}: one remote haptic device's state (no command; the bridge numbers it).
  bool is_device = false;
  int hand = 0;
  hal::HapticState device;
  // {"op": "control"}: the page asks to control the robot (access.hpp; granted when nobody does).
  bool is_control_request = false;
};

// Device states a page may send per hand: the page sends 60 per second.
inline constexpr double kMaxDeviceStatesPerSecond = 120.0;
inline constexpr double kDeviceStateBurst = 30.0;

struct PageCounters {
  std::uint64_t accepted = 0;
  std::array<std::uint64_t, kRefusalCount> refused{};
  std::uint64_t refusedTotal() const noexcept;
};

// Parses page messages: {"op": "mode", "mode": "bimanual"}, {"op": "reset"},
// {"op": "target", "position": [x, y, z], "orientation": [w, x, y, z]} (the object's pose in W,
// m and a unit quaternion), {"op": "hand", "hand": "left"|"right", "position": ..., "orientation":
// ...}, {"op": "modes", "hand": "left"|"right", "rotation": "pose"|"twist", "translation":
// "pose"|"twist"} (a device's command modes), {"op": "device", "hand": "left"|"right", "position":
// [3] (m, device frame D), "orientation": [w, x, y, z] (R_D_handle), "velocity": [3],
// "angular_velocity": [3], "clutch": true|false} (the console's handle as a Sigma.7 reads it:
// checked as the controller's link checks it, rate-limited per hand); any of them may carry "id" (a
// string of at most 32 characters, echoed back); {"op": "control"} asks for control of the robot.
class PageProtocol {
 public:
  explicit PageProtocol(const firmware::CommandLimits& limits = {});

  // seq: the sequence number the command gets; now_ns: hal::monotonicNs() (for the rate).
  PageVerdict parse(std::string_view text, std::uint32_t seq, std::int64_t now_ns);
  const PageCounters& counters() const noexcept { return counters_; }

 private:
  PageVerdict refuse(PageVerdict v, Refusal r, std::string reason);
  PageVerdict device(PageVerdict v, const nlohmann::json& m, std::int64_t now_ns);
  firmware::CommandValidator validator_;
  std::array<firmware::RateLimiter, 2> device_rate_;
  PageCounters counters_;
};

}  // namespace bimanual::console
