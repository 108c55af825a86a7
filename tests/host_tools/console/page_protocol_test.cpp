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
  EXPECT_EQ(p.counters().accepted, 4u);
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
  EXPECT_EQ(p.counters().refused[static_cast<std::size_t>(Refusal::kBadField)], 7u);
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

}  // namespace
}  // namespace bimanual::console
