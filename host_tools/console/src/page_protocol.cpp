#include "bimanual/host_tools/console/page_protocol.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "bimanual/control/pipeline/mode.hpp"
#include "bimanual/firmware/remote/remote_haptic.hpp"

namespace bimanual::console {
namespace {

using nlohmann::json;

// Throws std::invalid_argument naming the field.
template <std::size_t K>
std::array<double, K> numbers(const json& m, const char* key) {
  const auto it = m.find(key);
  if (it == m.end() || !it->is_array() || it->size() != K) {
    throw std::invalid_argument(std::string("'") + key + "' must be a list of " +
                                std::to_string(K) + " numbers");
  }
  std::array<double, K> out{};
  for (std::size_t i = 0; i < K; ++i) {
    // JSON has no NaN or Inf: a non-finite value can only arrive as a string or null.
    if (!(*it)[i].is_number()) {
      throw std::invalid_argument(std::string("'") + key + "' entry " + std::to_string(i) +
                                  " is not a number");
    }
    out[i] = (*it)[i].get<double>();
  }
  return out;
}

std::string text(const json& m, const char* key) {
  const auto it = m.find(key);
  if (it == m.end() || !it->is_string()) {
    throw std::invalid_argument(std::string("'") + key + "' must be a string");
  }
  return it->get<std::string>();
}

void pose(const json& m, firmware::Command& c) {
  c.position_W = numbers<3>(m, "position");
  c.orientation_W = numbers<4>(m, "orientation");
}

// Throws std::invalid_argument naming the field.
int handOf(const json& m) {
  const std::string hand = text(m, "hand");
  if (hand != "left" && hand != "right") {
    throw std::invalid_argument("'hand' must be left or right, not '" + hand + "'");
  }
  return hand == "left" ? 0 : 1;
}

// "pose" or "twist" (true). Throws std::invalid_argument naming the field.
bool twist(const json& m, const char* key) {
  const std::string v = text(m, key);
  if (v != "pose" && v != "twist") {
    throw std::invalid_argument(std::string("'") + key + "' must be pose or twist, not '" + v +
                                "'");
  }
  return v == "twist";
}

Eigen::Vector3d vector3(const json& m, const char* key) {
  const std::array<double, 3> a = numbers<3>(m, key);
  return {a[0], a[1], a[2]};
}

// The handle as a Sigma.7 reads it. Throws std::invalid_argument naming the field.
hal::HapticState deviceState(const json& m) {
  hal::HapticState s;
  s.position = vector3(m, "position");
  const std::array<double, 4> q = numbers<4>(m, "orientation");
  const double n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  if (!(std::abs(n2 - 1.0) <= 1e-6)) {
    throw std::invalid_argument("'orientation' is not a unit quaternion");
  }
  s.rotation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
  s.linear_velocity = vector3(m, "velocity");
  s.angular_velocity = vector3(m, "angular_velocity");
  const auto clutch = m.find("clutch");
  if (clutch == m.end() || !clutch->is_boolean()) {
    throw std::invalid_argument("'clutch' must be true or false");
  }
  s.buttons = clutch->get<bool>() ? hal::kButtonClutch : 0u;
  return s;
}

void fill(const json& m, const std::string& op, firmware::Command& c) {
  using firmware::CommandKind;
  if (op == "mode") {
    const std::string name = text(m, "mode");
    const auto mode = modeFromName(name);
    if (!mode) throw std::invalid_argument("unknown mode '" + name + "'");
    c.kind = static_cast<std::uint8_t>(CommandKind::kModeSwitch);
    c.mode = static_cast<std::uint8_t>(*mode);
  } else if (op == "reset") {
    c.kind = static_cast<std::uint8_t>(CommandKind::kReset);
  } else if (op == "target") {
    c.kind = static_cast<std::uint8_t>(CommandKind::kObjectTarget);
    pose(m, c);
  } else if (op == "modes") {
    c.kind = static_cast<std::uint8_t>(CommandKind::kCommandModes);
    c.hand = static_cast<std::uint8_t>(handOf(m));
    c.mode = static_cast<std::uint8_t>((twist(m, "rotation") ? firmware::kRotationTwist : 0) |
                                       (twist(m, "translation") ? firmware::kTranslationTwist : 0));
  } else {  // hand
    c.kind = static_cast<std::uint8_t>(CommandKind::kHandTarget);
    c.hand = static_cast<std::uint8_t>(handOf(m));
    pose(m, c);
  }
}

}  // namespace

const char* refusalName(Refusal r) noexcept {
  switch (r) {
    case Refusal::kNone:
      return "accepted";
    case Refusal::kTooLarge:
      return "too large";
    case Refusal::kMalformed:
      return "malformed";
    case Refusal::kUnknownOp:
      return "unknown operation";
    case Refusal::kBadField:
      return "bad field";
    case Refusal::kRejected:
      return "rejected by the command validator";
  }
  return "unknown";
}

std::uint64_t PageCounters::refusedTotal() const noexcept {
  std::uint64_t n = 0;
  for (const std::uint64_t r : refused) n += r;
  return n;
}

PageProtocol::PageProtocol(const firmware::CommandLimits& limits)
    : validator_(limits),
      device_rate_{firmware::RateLimiter(kMaxDeviceStatesPerSecond, kDeviceStateBurst),
                   firmware::RateLimiter(kMaxDeviceStatesPerSecond, kDeviceStateBurst)} {}

PageVerdict PageProtocol::device(PageVerdict v, const json& m, std::int64_t now_ns) {
  v.is_device = true;
  try {
    v.hand = handOf(m);
    v.device = deviceState(m);
  } catch (const std::invalid_argument& e) {
    return refuse(std::move(v), Refusal::kBadField, std::string("device: ") + e.what());
  }
  if (const char* problem = firmware::remoteStateProblem(v.device, hal::HapticLimits{})) {
    return refuse(std::move(v), Refusal::kRejected, std::string("device: ") + problem);
  }
  if (!device_rate_[static_cast<std::size_t>(v.hand)].take(now_ns)) {
    return refuse(std::move(v), Refusal::kRejected, "device: over the rate limit");
  }
  ++counters_.accepted;
  return v;
}

PageVerdict PageProtocol::refuse(PageVerdict v, Refusal r, std::string reason) {
  v.refusal = r;
  v.reason = std::move(reason);
  ++counters_.refused[static_cast<std::size_t>(r)];
  return v;
}

PageVerdict PageProtocol::parse(std::string_view text_in, std::uint32_t seq, std::int64_t now_ns) {
  PageVerdict v;
  if (text_in.size() > kMaxMessageBytes) {
    return refuse(std::move(v), Refusal::kTooLarge,
                  "message of " + std::to_string(text_in.size()) + " bytes (at most " +
                      std::to_string(kMaxMessageBytes) + ")");
  }
  const json m = json::parse(text_in, nullptr, /*allow_exceptions=*/false);
  if (!m.is_object()) return refuse(std::move(v), Refusal::kMalformed, "not a JSON object");
  if (const auto id = m.find("id"); id != m.end()) {
    if (!id->is_string() || id->get<std::string>().size() > 32) {
      return refuse(std::move(v), Refusal::kBadField, "'id' must be a string of <= 32 chars");
    }
    v.client_id = id->get<std::string>();
  }
  const auto op = m.find("op");
  const std::string name = op != m.end() && op->is_string() ? op->get<std::string>() : "";
  if (name == "device") return device(std::move(v), m, now_ns);
  if (name == "control") {
    v.is_control_request = true;
    ++counters_.accepted;
    return v;
  }
  if (name != "mode" && name != "reset" && name != "target" && name != "hand" && name != "modes") {
    return refuse(std::move(v), Refusal::kUnknownOp,
                  name.empty() ? "no 'op'" : "unknown op '" + name + "'");
  }
  v.command.seq = seq;
  v.command.stamp_ns = now_ns;
  try {
    fill(m, name, v.command);
  } catch (const std::invalid_argument& e) {
    return refuse(std::move(v), Refusal::kBadField, name + ": " + e.what());
  }
  const firmware::RejectReason r = validator_.validate(v.command, now_ns);
  if (r != firmware::RejectReason::kNone) {
    return refuse(std::move(v), Refusal::kRejected, name + ": " + firmware::rejectReasonText(r));
  }
  ++counters_.accepted;
  return v;
}

}  // namespace bimanual::console
