// State-machine events -> published EventSample, and bounded event text.
#include "bimanual/firmware/loop/telemetry_events.hpp"

#include <gtest/gtest.h>

#include <string>

#include "bimanual/firmware/alloc_probe/alloc_probe.hpp"

namespace bimanual::firmware {
namespace {

TEST(TelemetryEvents, FaultEventCarriesFaultCodeAndText) {
  Event e;
  e.cycle = 42;
  e.from = Mode::kBimanual;
  e.to = Mode::kFault;
  e.fault = FaultCode::kTorqueLimit;
  e.fault_detail = 3;
  const EventSample s = toEventSample(e, 123);
  EXPECT_EQ(s.cycle, 42u);
  EXPECT_EQ(s.stamp_ns, 123);
  EXPECT_EQ(s.from_mode, Mode::kBimanual);
  EXPECT_EQ(s.to_mode, Mode::kFault);
  EXPECT_EQ(s.severity, EventSeverity::kFault);
  EXPECT_EQ(s.reason, static_cast<std::uint16_t>(FaultCode::kTorqueLimit));
  EXPECT_EQ(std::string(s.text.data()), "fault torque_limit detail 3");
}

TEST(TelemetryEvents, RequestEventsAreOffsetAndRefusalsAreWarnings) {
  Event e;
  e.from = Mode::kIdle;
  e.to = Mode::kIdle;
  e.request = Request::kBimanual;
  e.accepted = false;
  const EventSample s = toEventSample(e, 0);
  EXPECT_EQ(s.reason, kEventReasonRequestBase + static_cast<std::uint16_t>(Request::kBimanual));
  EXPECT_EQ(s.severity, EventSeverity::kWarning);
  EXPECT_EQ(std::string(s.text.data()),
            "request bimanual refused: not allowed in idle (from there: teleop)");
}

TEST(TelemetryEvents, ARefusedRequestCarriesTheCommandItAnswers) {
  Event e;
  e.from = Mode::kBimanual;
  e.to = Mode::kBimanual;
  e.request = Request::kTeleop;
  e.accepted = false;
  e.command_seq = 4711;
  const EventSample s = toEventSample(e, 0);
  EXPECT_EQ(s.command_seq, 4711u);
  EXPECT_EQ(std::string(s.text.data()),
            "request teleop refused: not allowed in bimanual (from there: release)");
  e.from = Mode::kBoot;
  EXPECT_EQ(std::string(toEventSample(e, 0).text.data()),
            "request teleop refused: not allowed in boot (from there: nothing)");
}

TEST(TelemetryEvents, PlainTransitionNamesBothModes) {
  Event e;
  e.from = Mode::kBoot;
  e.to = Mode::kIdle;
  const EventSample s = toEventSample(e, 0);
  EXPECT_EQ(s.reason, 0u);
  EXPECT_EQ(std::string(s.text.data()), "boot -> idle");
}

TEST(TelemetryEvents, ARefusedGraspCarriesTheLimitItBreaks) {
  Event e;
  e.from = e.to = Mode::kTeleop;
  e.request = Request::kBimanual;
  e.accepted = false;
  e.grasp.limit = seiko::GraspLimit::kTorsion;
  e.grasp.hand = 0;
  e.grasp.excess = 0.974;
  const EventSample s = toEventSample(e, 0);
  EXPECT_EQ(s.severity, EventSeverity::kWarning);
  EXPECT_EQ(std::string(s.text.data()),
            "request bimanual refused: left pad torsion over by 0.97 N*m");
}

TEST(TelemetryEvents, TextIsTruncatedAndTerminated) {
  EventSample s;
  setEventText(s, std::string(200, 'x'));
  EXPECT_EQ(std::string(s.text.data()).size(), kEventTextSize - 1);
  setEventText(s, "short");
  EXPECT_EQ(std::string(s.text.data()), "short");
}

TEST(TelemetryEvents, ConversionAllocatesNothing) {
  Event e;
  e.fault = FaultCode::kSeikoFailure;
  bimanual::rt::AllocationScope scope;
  for (int i = 0; i < 100; ++i) {
    e.cycle = static_cast<std::uint64_t>(i);
    volatile char c = toEventSample(e, i).text[0];
    (void)c;
  }
  EXPECT_EQ(scope.count(), 0u);
}

TEST(TelemetryEvents, ModeNamesRoundTrip) {
  for (std::uint8_t id = 0; id < kModeCount; ++id) {
    const auto mode = modeFromName(modeName(id));
    ASSERT_TRUE(mode.has_value());
    EXPECT_EQ(static_cast<std::uint8_t>(*mode), id);
  }
  EXPECT_FALSE(modeFromName("warp").has_value());
  EXPECT_STREQ(modeName(static_cast<std::uint8_t>(99)), "unknown");
}

}  // namespace
}  // namespace bimanual::firmware
