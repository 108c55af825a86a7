// What the page may send: each operation parsed into the controller's command, each bad message
// refused with its kind and a reason naming the field, counted, and nothing sent for it.
#include "bimanual/host_tools/console/page_protocol.hpp"

#include <gtest/gtest.h>

#include <string>

namespace bimanual::console {
namespace {

using firmware::CommandKind;

TEST(PageProtocol, EachOperationBecomesItsCommand) {
  PageProtocol p;
  PageVerdict v = p.parse(R"({"op": "mode", "mode": "bimanual", "id": "b7"})", 11, 0);
  ASSERT_EQ(v.refusal, Refusal::kNone) << v.reason;
  EXPECT_EQ(v.command.seq, 11u);
  EXPECT_EQ(v.command.kind, static_cast<std::uint8_t>(CommandKind::kModeSwitch));
  EXPECT_EQ(v.command.mode, static_cast<std::uint8_t>(Mode::kBimanual));
  EXPECT_EQ(v.client_id, "b7");
  EXPECT_FALSE(v.is_control_request);
  v = p.parse(R"({"op": "control"})", 10, 0);  // a request for control: no command
  ASSERT_EQ(v.refusal, Refusal::kNone) << v.reason;
  EXPECT_TRUE(v.is_control_request);
  EXPECT_FALSE(v.is_device);
  v = p.parse(R"({"op": "hand", "hand": "right", "position": [0.5, -0.4, 0.3],
                  "orientation": [0, 1, 0, 0]})",
              12, 1000000000);
  ASSERT_EQ(v.refusal, Refusal::kNone) << v.reason;
  EXPECT_EQ(v.command.kind, static_cast<std::uint8_t>(CommandKind::kHandTarget));
  EXPECT_EQ(v.command.hand, 1);
  EXPECT_EQ(v.command.position_W[1], -0.4);
  EXPECT_EQ(v.command.orientation_W[1], 1.0);
  v = p.parse(R"({"op": "target", "position": [0.5, -0.3, 0.4], "orientation": [1, 0, 0, 0]})", 13,
              2000000000);
  EXPECT_EQ(v.refusal, Refusal::kNone) << v.reason;
  EXPECT_EQ(v.command.kind, static_cast<std::uint8_t>(CommandKind::kObjectTarget));
  v = p.parse(R"({"op": "reset"})", 14, 3000000000);
  EXPECT_EQ(v.command.kind, static_cast<std::uint8_t>(CommandKind::kReset));
  v = p.parse(R"({"op": "modes", "hand": "left", "rotation": "pose", "translation": "twist"})", 15,
              4000000000);
  ASSERT_EQ(v.refusal, Refusal::kNone) << v.reason;
  EXPECT_EQ(v.command.kind, static_cast<std::uint8_t>(CommandKind::kCommandModes));
  EXPECT_EQ(v.command.hand, 0);
  EXPECT_EQ(v.command.mode, firmware::kTranslationTwist);
  EXPECT_EQ(p.counters().accepted, 6u);
  EXPECT_EQ(p.counters().refusedTotal(), 0u);
}

struct Bad {
  std::string text;
  Refusal refusal;
  std::string reason;
};

TEST(PageProtocol, BadMessagesAreRefusedWithTheirReasonAndCounted) {
  const Bad cases[] = {
      {std::string(kMaxMessageBytes + 1, ' '), Refusal::kTooLarge,
       "message of 4097 bytes (at most 4096)"},
      {"{\"op\": \"mode\"", Refusal::kMalformed, "not a JSON object"},
      {"[1, 2]", Refusal::kMalformed, "not a JSON object"},
      {R"({"mode": "idle"})", Refusal::kUnknownOp, "no 'op'"},
      {R"({"op": "fly"})", Refusal::kUnknownOp, "unknown op 'fly'"},
      {R"({"op": "modes", "hand": "left", "rotation": "velocity", "translation": "twist"})",
       Refusal::kBadField, "modes: 'rotation' must be pose or twist, not 'velocity'"},
      {R"({"op": "mode", "mode": "dance"})", Refusal::kBadField, "mode: unknown mode 'dance'"},
      {R"({"op": "mode", "mode": 3})", Refusal::kBadField, "mode: 'mode' must be a string"},
      {R"({"op": "hand", "hand": "middle", "position": [0, 0, 0], "orientation": [1, 0, 0, 0]})",
       Refusal::kBadField, "hand: 'hand' must be left or right, not 'middle'"},
      {R"({"op": "target", "position": [0.5, 0.1], "orientation": [1, 0, 0, 0]})",
       Refusal::kBadField, "target: 'position' must be a list of 3 numbers"},
      {R"({"op": "target", "position": [0.5, "NaN", 0.3], "orientation": [1, 0, 0, 0]})",
       Refusal::kBadField, "target: 'position' entry 1 is not a number"},
      {R"({"op": "target", "position": [0.5, 0, 0.3], "orientation": [1, 0, 0, null]})",
       Refusal::kBadField, "target: 'orientation' entry 3 is not a number"},
      {R"({"op": "target", "position": [9.5, 0, 0.3], "orientation": [1, 0, 0, 0]})",
       Refusal::kRejected, "target: target position outside workspace"},
      {R"({"op": "target", "position": [0.5, 0, 0.3], "orientation": [2, 0, 0, 0]})",
       Refusal::kRejected, "target: orientation quaternion not unit norm"},
      {R"({"op": "reset", "id": 7})", Refusal::kBadField, "'id' must be a string of <= 32 chars"},
  };
  PageProtocol p;
  std::uint64_t n = 0;
  for (const Bad& b : cases) {
    const PageVerdict v = p.parse(b.text, 1, 0);
    EXPECT_EQ(v.refusal, b.refusal) << b.text << ": " << v.reason;
    EXPECT_EQ(v.reason, b.reason) << b.text;
    EXPECT_EQ(p.counters().refusedTotal(), ++n);
  }
  EXPECT_EQ(p.counters().accepted, 0u);
  EXPECT_EQ(p.counters().refused[static_cast<std::size_t>(Refusal::kBadField)], 8u);
}

TEST(PageProtocol, AFloodIsRefusedByTheControllersRateLimit) {
  firmware::CommandLimits limits;  // the controller's defaults: 20 per second, bursts of 5
  PageProtocol p(limits);
  int accepted = 0;
  for (int i = 0; i < 50; ++i) {  // 50 within 1 ms
    const PageVerdict v = p.parse(R"({"op": "reset"})", static_cast<std::uint32_t>(i), i * 20000);
    if (v.refusal == Refusal::kNone)
      ++accepted;
    else
      EXPECT_EQ(v.reason, "reset: command rate limit exceeded");
  }
  EXPECT_EQ(accepted, 5);
  EXPECT_EQ(p.counters().refused[static_cast<std::size_t>(Refusal::kRejected)], 45u);
  // A second later the budget has refilled.
  EXPECT_EQ(p.parse(R"({"op": "reset"})", 99, 1000000000).refusal, Refusal::kNone);
}

// The handle's state, as handles.js sends it.
std::string deviceMessage(const std::string& hand, const std::string& position,
                          const std::string& orientation = "[1, 0, 0, 0]",
                          const std::string& clutch = "false") {
  return R"({"op": "device", "hand": ")" + hand + R"(", "position": )" + position +
         R"(, "orientation": )" + orientation +
         R"(, "velocity": [0.1, 0, 0], "angular_velocity": [0, 0, 0], "clutch": )" + clutch + "}";
}

TEST(PageProtocol, ADeviceStateBecomesAHapticStateNotACommand) {
  PageProtocol p;
  const PageVerdict v =
      p.parse(deviceMessage("left", "[0.01, -0.02, 0.03]", "[0, 0, 0, 1]", "true"), 1, 0);
  ASSERT_EQ(v.refusal, Refusal::kNone) << v.reason;
  EXPECT_TRUE(v.is_device);
  EXPECT_EQ(v.hand, 0);
  EXPECT_EQ(v.device.position, Eigen::Vector3d(0.01, -0.02, 0.03));
  EXPECT_TRUE(v.device.rotation.isApprox(
      Eigen::Vector3d(-1, -1, 1).asDiagonal().toDenseMatrix()));  // 180 deg about z
  EXPECT_EQ(v.device.linear_velocity.x(), 0.1);
  EXPECT_EQ(v.device.buttons, hal::kButtonClutch);
  EXPECT_EQ(p.counters().accepted, 1u);
}

TEST(PageProtocol, BadDeviceStatesAreRefusedWithTheReason) {
  const Bad cases[] = {
      {deviceMessage("middle", "[0, 0, 0]"), Refusal::kBadField,
       "device: 'hand' must be left or right, not 'middle'"},
      {deviceMessage("right", "[0, 0]"), Refusal::kBadField,
       "device: 'position' must be a list of 3 numbers"},
      {deviceMessage("right", "[0, 0, 0]", "[0.9, 0, 0, 0]"), Refusal::kBadField,
       "device: 'orientation' is not a unit quaternion"},
      {deviceMessage("right", "[0, 0, 0]", "[1, 0, 0, 0]", "1"), Refusal::kBadField,
       "device: 'clutch' must be true or false"},
      {deviceMessage("right", "[0.2, 0, 0]"), Refusal::kRejected,
       "device: the handle is outside the device workspace"},
  };
  PageProtocol p;
  for (const Bad& b : cases) {
    const PageVerdict v = p.parse(b.text, 1, 0);
    EXPECT_EQ(v.refusal, b.refusal) << b.text;
    EXPECT_EQ(v.reason, b.reason) << b.text;
  }
  EXPECT_EQ(p.counters().refusedTotal(), 5u);
}

TEST(PageProtocol, DeviceStatesBeyondTheirRateAreRefusedPerHand) {
  PageProtocol p;
  int refused = 0;
  for (int i = 0; i < 100; ++i) {  // 100 at once: the burst passes, the rest is over the rate
    const PageVerdict v = p.parse(deviceMessage("right", "[0, 0, 0]"), 1, 1000);
    if (v.refusal == Refusal::kRejected) {
      EXPECT_EQ(v.reason, "device: over the rate limit");
      ++refused;
    }
  }
  EXPECT_EQ(refused, 100 - static_cast<int>(kDeviceStateBurst));
  EXPECT_EQ(p.parse(deviceMessage("left", "[0, 0, 0]"), 1, 1000).refusal, Refusal::kNone)
      << "the other hand has its own budget";
  // 60 per second, as the page sends them, always pass.
  PageProtocol q;
  for (int i = 0; i < 600; ++i) {
    const std::int64_t t = static_cast<std::int64_t>(i) * 1000000000 / 60;
    ASSERT_EQ(q.parse(deviceMessage("right", "[0, 0, 0]"), 1, t).refusal, Refusal::kNone) << i;
  }
}

}  // namespace
}  // namespace bimanual::console
