// In-process DDS tests of the telemetry publisher and the command subscriber (label dds; each
// test uses its own domain id and the loopback-only configuration).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "bimanual/firmware/alloc_probe/alloc_probe.hpp"
#include "bimanual/firmware/telemetry/commands_subscriber.hpp"
#include "bimanual/firmware/telemetry/remote_device_link.hpp"
#include "bimanual/firmware/telemetry/remote_device_msg.hpp"
#include "bimanual/firmware/telemetry/telemetry_publisher.hpp"
#include "bimanual_msgs.h"

namespace bimanual::firmware {
namespace {

using namespace std::chrono_literals;

DdsOptions domain(std::uint32_t id) {
  unsetenv("CYCLONEDDS_URI");  // the tests exercise the built-in loopback default
  DdsOptions o;
  o.domain_id = id;
  return o;
}

bool waitFor(const std::function<bool()>& done, std::chrono::milliseconds timeout = 5000ms) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(2ms);
  }
  return true;
}

// A keep-all reliable reader that counts (and keeps) what it takes.
template <typename Msg>
struct TestReader {
  TestReader(const DdsParticipant& p, const dds_topic_descriptor_t* desc, const char* name,
             bool transient_local = false) {
    dds_qos_t* qos = dds_create_qos();
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
    if (transient_local) dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
    reader = ddsCheck(
        dds_create_reader(p.handle(), createTopic(p.handle(), desc, name), qos, nullptr), name);
    dds_delete_qos(qos);
  }
  ~TestReader() { dds_delete(reader); }
  std::size_t takeAll() {
    Msg m{};
    void* ptr = &m;
    dds_sample_info_t info{};
    while (dds_take(reader, &ptr, &info, 1, 1) > 0) {
      if (info.valid_data) got.push_back(m);
    }
    return got.size();
  }
  bool matched() {
    dds_subscription_matched_status_t s{};
    dds_get_subscription_matched_status(reader, &s);
    return s.current_count > 0;
  }
  dds_entity_t reader = 0;
  std::vector<Msg> got;
};

TelemetrySample sampleFor(std::uint64_t cycle) {
  TelemetrySample s;
  s.cycle = cycle;
  s.stamp_ns = static_cast<std::int64_t>(cycle) * 1000000;
  s.mode = Mode::kBimanual;
  s.arms[1].q[3] = 0.25 + static_cast<double>(cycle);
  s.arms[0].tau_commanded[6] = -1.5;
  s.object.position_adapted_W = {0.1, 0.2, 0.3};
  s.object.wrench_right_C[5] = 17.0;
  s.seiko.iterations = 9;
  s.loop.overruns = 4;
  return s;
}

TEST(TelemetryDds, ParticipantUsesTheLoopbackConfigurationByDefault) {
  DdsParticipant p(domain(101));
  EXPECT_NE(p.configSource().find("loopback"), std::string::npos) << p.configSource();
  EXPECT_NE(std::string(loopbackConfigXml()).find("127.0.0.1"), std::string::npos);
  EXPECT_NE(std::string(loopbackConfigXml()).find("<AllowMulticast>false"), std::string::npos);
}

TEST(TelemetryDds, ParticipantAcceptsAnExplicitConfigFile) {
  DdsOptions o = domain(102);
  o.config = std::string(BIMANUAL_SOURCE_DIR) + "/config/cyclonedds-loopback.xml";
  DdsParticipant p(o);
  EXPECT_NE(p.configSource().find("--dds-config"), std::string::npos);
  DdsOptions bad = domain(103);
  bad.config = "/nonexistent/cyclonedds.xml";
  EXPECT_THROW(DdsParticipant{bad}, std::runtime_error);
}

// The DDS flags of `words` (after a program name), on top of `defaults`.
DdsOptions ddsFlags(const std::vector<std::string>& words, DdsOptions defaults = {}) {
  std::vector<const char*> argv = {"prog"};
  for (const std::string& w : words) argv.push_back(w.c_str());
  const cli::Args args(static_cast<int>(argv.size()), argv.data(), cli::withFlags({}, kDdsFlags));
  return ddsOptionsFrom(args, defaults);
}

std::string ddsRefusal(std::vector<std::string> words) {
  try {
    ddsFlags(std::move(words));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(TelemetryDds, DdsFlagsNameBadValues) {
  DdsOptions defaults;
  defaults.security.identity = "station";
  const DdsOptions o = ddsFlags({"--domain", "7", "--dds-config", "x.xml"}, defaults);
  EXPECT_EQ(o.domain_id, 7u);
  EXPECT_EQ(o.config, "x.xml");
  EXPECT_EQ(o.security.identity, "station");  // the tool's default stays unless --identity
  EXPECT_EQ(ddsFlags({"--security", "/s", "--identity", "observer"}).security.identity, "observer");
  EXPECT_EQ(ddsRefusal({"--domain", "231"}), "--domain: '231' must be a whole number in [0, 230]");
  EXPECT_EQ(ddsRefusal({"--domain", "x"}), "--domain: 'x' is not a whole number");
  EXPECT_EQ(ddsRefusal({"--dds-config", ""}), "--dds-config needs a file or XML");
  EXPECT_EQ(ddsRefusal({"--identity", ""}), "--identity needs a non-empty value");
  EXPECT_EQ(ddsRefusal({"--system", "a.yaml", "--security", "/s"}),
            "--system and --security both name the security folder: give one");
  EXPECT_EQ(ddsRefusal({"--domain", "1", "--domain", "2"}), "--domain is given twice");
}

TEST(TelemetryDds, PublishesEachTopicAtItsDecimation) {
  DdsParticipant p(domain(104));
  TelemetryConfig config;
  config.decimation = {1, 2, 5, 10};
  TelemetryPublisher pub(p, config);
  TestReader<bimanual_msgs_msg_dds__ArmState_> arm(p, &bimanual_msgs_msg_dds__ArmState__desc,
                                                   topics::kArmState);
  TestReader<bimanual_msgs_msg_dds__ObjectState_> obj(p, &bimanual_msgs_msg_dds__ObjectState__desc,
                                                      topics::kObjectState);
  TestReader<bimanual_msgs_msg_dds__SeikoStatus_> seiko(
      p, &bimanual_msgs_msg_dds__SeikoStatus__desc, topics::kSeikoStatus);
  TestReader<bimanual_msgs_msg_dds__LoopStats_> loop(p, &bimanual_msgs_msg_dds__LoopStats__desc,
                                                     topics::kLoopStats);
  ASSERT_TRUE(
      waitFor([&] { return arm.matched() && obj.matched() && seiko.matched() && loop.matched(); }));
  for (std::uint64_t c = 0; c < 100; ++c) ASSERT_TRUE(pub.rings().push(sampleFor(c)));
  pub.drainOnce();
  ASSERT_TRUE(waitFor([&] {
    return arm.takeAll() >= 200 && obj.takeAll() >= 50 && seiko.takeAll() >= 20 &&
           loop.takeAll() >= 10;
  })) << arm.got.size()
      << " " << obj.got.size() << " " << seiko.got.size() << " " << loop.got.size();
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(arm.takeAll(), 200u);  // two arms per cycle
  EXPECT_EQ(obj.takeAll(), 50u);
  EXPECT_EQ(seiko.takeAll(), 20u);
  EXPECT_EQ(loop.takeAll(), 10u);
  EXPECT_EQ(pub.stats().samples_pushed, 100u);  // arm_state wants every cycle
  // Content survives the conversion.
  const auto& a = arm.got[2 * 7 + 1];
  EXPECT_EQ(a.cycle, 7u);
  EXPECT_EQ(a.arm, 1u);
  EXPECT_EQ(a.mode, static_cast<std::uint8_t>(Mode::kBimanual));
  EXPECT_DOUBLE_EQ(a.q[3], 7.25);
  EXPECT_DOUBLE_EQ(arm.got[0].tau_commanded[6], -1.5);
  EXPECT_EQ(obj.got[3].cycle, 6u);
  EXPECT_DOUBLE_EQ(obj.got[3].position_adapted_W[2], 0.3);
  EXPECT_DOUBLE_EQ(obj.got[3].wrench_right_C[5], 17.0);
  EXPECT_EQ(seiko.got[1].cycle, 5u);
  EXPECT_EQ(seiko.got[1].iterations, 9u);
  EXPECT_EQ(loop.got[9].cycle, 90u);
  EXPECT_EQ(loop.got[9].overruns, 4u);
}

TEST(TelemetryDds, SamplesNoTopicWantsTakeNoRingSpace) {
  DdsParticipant p(domain(105));
  TelemetryConfig config;
  config.sample_ring_capacity = 8;
  config.decimation = {10, 10, 0, 10};
  TelemetryPublisher pub(p, config);
  for (std::uint64_t c = 0; c < 80; ++c) EXPECT_TRUE(pub.rings().push(sampleFor(c)));
  const TelemetryStats s = pub.stats();
  EXPECT_EQ(s.samples_pushed, 8u);
  EXPECT_EQ(s.samples_skipped, 72u);
  EXPECT_EQ(s.samples_dropped, 0u);
}

TEST(TelemetryDds, FullRingDropsAreCountedAndPublishedInLoopStats) {
  DdsParticipant p(domain(106));
  TelemetryConfig config;
  config.sample_ring_capacity = 4;
  config.decimation = {0, 0, 0, 1};
  TelemetryPublisher pub(p, config);
  TestReader<bimanual_msgs_msg_dds__LoopStats_> loop(p, &bimanual_msgs_msg_dds__LoopStats__desc,
                                                     topics::kLoopStats);
  ASSERT_TRUE(waitFor([&] { return loop.matched(); }));
  int accepted = 0;
  for (std::uint64_t c = 0; c < 10; ++c) accepted += pub.rings().push(sampleFor(c)) ? 1 : 0;
  EXPECT_EQ(accepted, 4);  // no consumer ran: the ring holds 4, the rest is dropped, not waited on
  EXPECT_EQ(pub.stats().samples_dropped, 6u);
  pub.drainOnce();
  ASSERT_TRUE(waitFor([&] { return loop.takeAll() >= 4; }));
  EXPECT_EQ(loop.got[0].cycle, 0u);  // the oldest samples were kept
  EXPECT_EQ(loop.got[3].cycle, 3u);
  EXPECT_EQ(loop.got[3].ring_drops, 6u);
}

TEST(TelemetryDds, EventsArriveWithTextAndLateSubscribersGetRecentOnes) {
  DdsParticipant p(domain(107));
  TelemetryPublisher pub(p, TelemetryConfig{});
  EventSample e;
  e.cycle = 12;
  e.from_mode = Mode::kBimanual;
  e.to_mode = Mode::kFault;
  e.severity = EventSeverity::kFault;
  e.reason = 7;
  setEventText(e, "fault seiko_failure detail 0");
  ASSERT_TRUE(pub.rings().pushEvent(e));
  pub.drainOnce();
  // Subscribes only after the event was written: transient-local durability delivers it.
  TestReader<bimanual_msgs_msg_dds__Event_> events(p, &bimanual_msgs_msg_dds__Event__desc,
                                                   topics::kEvents, true);
  ASSERT_TRUE(waitFor([&] { return events.takeAll() >= 1; }));
  EXPECT_EQ(events.got[0].cycle, 12u);
  EXPECT_EQ(events.got[0].to_mode, static_cast<std::uint8_t>(Mode::kFault));
  EXPECT_EQ(events.got[0].reason, 7u);
  EXPECT_STREQ(events.got[0].text, "fault seiko_failure detail 0");
}

TEST(TelemetryDds, RtSidePushAllocatesNothingWhileThePublisherThreadWrites) {
  DdsParticipant p(domain(108));
  TelemetryPublisher pub(p, TelemetryConfig{});
  TestReader<bimanual_msgs_msg_dds__ArmState_> arm(p, &bimanual_msgs_msg_dds__ArmState__desc,
                                                   topics::kArmState);
  ASSERT_TRUE(waitFor([&] { return arm.matched(); }));
  pub.start();
  TelemetrySample s = sampleFor(0);
  EventSample e;
  std::uint64_t allocations = 0;
  {
    bimanual::rt::AllocationScope scope;  // counts this (the "RT") thread only
    for (std::uint64_t c = 0; c < 2000; ++c) {
      s.cycle = c;
      pub.rings().push(s);
      if (c % 100 == 0) pub.rings().pushEvent(e);
      if (c % 50 == 0) std::this_thread::sleep_for(1ms);
    }
    allocations = scope.count();
  }
  EXPECT_EQ(allocations, 0u);
  pub.stop();
  EXPECT_GT(pub.stats().writes, 0u);  // meanwhile the publisher thread did call dds_write
  EXPECT_EQ(pub.stats().samples_drained, pub.stats().samples_pushed);
}

// --- commands ---

struct CommandPeer {
  explicit CommandPeer(const DdsParticipant& p)
      : status(p, &bimanual_msgs_msg_dds__CommandStatus__desc, topics::kCommandStatus) {
    dds_qos_t* qos = makeCommandQos();
    writer = ddsCheck(
        dds_create_writer(
            p.handle(),
            createTopic(p.handle(), &bimanual_msgs_msg_dds__Command__desc, topics::kCommand), qos,
            nullptr),
        "command writer");
    dds_delete_qos(qos);
  }
  bool matched() {
    dds_publication_matched_status_t s{};
    dds_get_publication_matched_status(writer, &s);
    return s.current_count > 0 && status.matched();
  }
  void send(std::uint32_t seq, std::uint8_t kind, std::uint8_t mode = 0, double x = 0.5) {
    bimanual_msgs_msg_dds__Command_ m{};
    m.seq = seq;
    m.kind = kind;
    m.mode = mode;
    m.position_W[0] = x;
    m.position_W[2] = 0.4;
    m.orientation_W[0] = 1.0;
    ASSERT_GE(dds_write(writer, &m), 0);
  }
  dds_entity_t writer = 0;
  TestReader<bimanual_msgs_msg_dds__CommandStatus_> status;
};

constexpr auto kMode = static_cast<std::uint8_t>(CommandKind::kModeSwitch);
constexpr auto kTarget = static_cast<std::uint8_t>(CommandKind::kObjectTarget);

TEST(CommandsDds, ValidCommandsReachTheRingAndBadOnesAreRejectedWithAReason) {
  DdsParticipant p(domain(109));
  CommandSubscriberConfig config;
  config.limits.max_commands_per_second = 1000.0;
  config.limits.burst = 100.0;
  CommandSubscriber sub(p, config);
  CommandPeer peer(p);
  ASSERT_TRUE(waitFor([&] { return peer.matched(); }));
  sub.start();
  peer.send(1, kMode, static_cast<std::uint8_t>(Mode::kBimanual));
  peer.send(2, kTarget, 0, std::numeric_limits<double>::quiet_NaN());
  peer.send(3, kMode, 77);
  peer.send(4, kTarget, 0, 9.0);  // outside the workspace
  peer.send(5, 250);
  peer.send(6, kTarget, 0, 0.6);
  ASSERT_TRUE(waitFor([&] { return peer.status.takeAll() >= 6; }));
  sub.stop();
  std::vector<Command> accepted;
  Command c;
  while (sub.popAccepted(c)) accepted.push_back(c);
  ASSERT_EQ(accepted.size(), 2u);
  EXPECT_EQ(accepted[0].seq, 1u);
  EXPECT_EQ(accepted[0].mode, static_cast<std::uint8_t>(Mode::kBimanual));
  EXPECT_EQ(accepted[1].seq, 6u);
  EXPECT_DOUBLE_EQ(accepted[1].position_W[0], 0.6);
  const RejectReason expected[] = {RejectReason::kNone,        RejectReason::kNonFinite,
                                   RejectReason::kUnknownMode, RejectReason::kPositionOutOfRange,
                                   RejectReason::kUnknownKind, RejectReason::kNone};
  for (std::size_t i = 0; i < 6; ++i) {
    const auto& st = peer.status.got[i];
    EXPECT_EQ(st.seq, i + 1);
    EXPECT_EQ(st.reason, static_cast<std::uint16_t>(expected[i])) << "seq " << i + 1;
    EXPECT_EQ(st.accepted, expected[i] == RejectReason::kNone);
    EXPECT_STREQ(st.text, rejectReasonText(expected[i]));
  }
  const CommandReport report = sub.report();
  EXPECT_EQ(report.counters.accepted, 2u);
  EXPECT_EQ(report.counters.rejected, 4u);
  EXPECT_EQ(report.last_rejected_seq, 5u);
  EXPECT_EQ(report.last_rejected_reason, RejectReason::kUnknownKind);
}

TEST(CommandsDds, AFloodIsRateLimited) {
  DdsParticipant p(domain(110));
  CommandSubscriberConfig config;
  config.limits.max_commands_per_second = 2.0;
  config.limits.burst = 5.0;
  CommandSubscriber sub(p, config);
  CommandPeer peer(p);
  ASSERT_TRUE(waitFor([&] { return peer.matched(); }));
  // 40 commands in chunks of 10 (the command history is 16 deep: a bigger burst would be thinned
  // by DDS itself before validation sees it), all well within one second.
  for (std::uint32_t chunk = 0; chunk < 4; ++chunk) {
    for (std::uint32_t i = 0; i < 10; ++i) {
      peer.send(chunk * 10 + i, kMode, static_cast<std::uint8_t>(Mode::kIdle));
    }
    ASSERT_TRUE(waitFor([&] {
      sub.poll(10ms);
      return sub.report().counters.accepted + sub.report().counters.rejected >= 10 * (chunk + 1);
    }));
  }
  const CommandReport r = sub.report();
  // 5 of burst plus at most a couple refilled during the (sub-second) flood.
  EXPECT_GE(r.counters.accepted, 5u);
  EXPECT_LE(r.counters.accepted, 8u);
  EXPECT_EQ(r.counters.rejected_by_reason[static_cast<std::size_t>(RejectReason::kRateLimited)],
            40u - r.counters.accepted);
}

TEST(CommandsDds, AFullRingToTheLoopRejectsInsteadOfBlocking) {
  DdsParticipant p(domain(111));
  CommandSubscriberConfig config;
  config.accepted_ring_capacity = 2;
  config.limits.max_commands_per_second = 1000.0;
  config.limits.burst = 100.0;
  CommandSubscriber sub(p, config);
  // No DDS needed for this: handle() is what poll() calls for every taken sample.
  Command c;
  c.kind = kMode;
  c.mode = static_cast<std::uint8_t>(Mode::kIdle);
  EXPECT_EQ(sub.handle(c, 0), RejectReason::kNone);
  EXPECT_EQ(sub.handle(c, 0), RejectReason::kNone);
  EXPECT_EQ(sub.handle(c, 0), RejectReason::kQueueFull);
  EXPECT_EQ(sub.report().counters.accepted, 2u);
  EXPECT_EQ(sub.report().counters.rejected, 1u);
  Command out;
  bimanual::rt::AllocationScope scope;  // the RT side's pop allocates nothing
  EXPECT_TRUE(sub.popAccepted(out));
  EXPECT_TRUE(sub.popAccepted(out));
  EXPECT_FALSE(sub.popAccepted(out));
  EXPECT_EQ(scope.count(), 0u);
}

// The remote devices' link: the station's states reach the device of their hand, bad ones are
// refused with the reason and counted, and what the loop writes comes back as feedback.
TEST(RemoteDeviceLink, StatesReachTheirDeviceBadOnesAreRefusedAndFeedbackComesBack) {
  DdsParticipant p(domain(112));
  RemoteHaptic left(0, {}), right(1, {});
  for (RemoteHaptic* d : {&left, &right}) {
    ASSERT_TRUE(d->open().ok() && d->configure().ok() && d->start().ok());
  }
  RemoteDeviceLink link(p, {&left, &right});
  link.start();
  TestReader<RemoteFeedbackMsg> feedback(p, &bimanual_msgs_msg_dds__RemoteFeedback__desc,
                                         topics::kRemoteFeedback);
  dds_qos_t* qos = makeTelemetryQos();
  const dds_entity_t writer =
      ddsCheck(dds_create_writer(p.handle(),
                                 createTopic(p.handle(), &bimanual_msgs_msg_dds__RemoteDevice__desc,
                                             topics::kRemoteDevice),
                                 qos, nullptr),
               "writer");
  dds_delete_qos(qos);
  hal::HapticState good;
  good.position = Eigen::Vector3d(0.01, 0.0, 0.0);
  good.sequence = 1;
  RemoteDeviceMsg bad_hand = msgOf(good, 1), bad_quaternion = msgOf(good, 1), far = msgOf(good, 1);
  bad_hand.hand = 5;
  bad_quaternion.orientation_D[0] = 0.5;
  far.position_D[0] = 0.5;
  for (const RemoteDeviceMsg* m : {&bad_hand, &bad_quaternion, &far}) {
    ASSERT_GE(dds_write(writer, m), 0);
  }
  const RemoteDeviceMsg m = msgOf(good, 1);
  ASSERT_TRUE(waitFor([&] {
    (void)dds_write(writer, &m);  // until the reader has matched
    hal::HapticState s;
    return right.read(s).ok() && right.link() == RemoteLink::kLive;
  }));
  hal::HapticState s;
  ASSERT_TRUE(right.read(s).ok());
  EXPECT_DOUBLE_EQ(s.position.x(), 0.01);
  EXPECT_EQ(left.link(), RemoteLink::kWaiting) << "a state reaches its own hand only";
  ASSERT_TRUE(waitFor([&] { return link.report().states_refused >= 3; }));
  const RemoteLinkReport r = link.report();
  EXPECT_EQ(r.states_refused, 3u);
  EXPECT_EQ(r.last_refusal, "the handle is outside the device workspace");
  hal::HapticCommand c;
  c.enable = true;
  c.force = Eigen::Vector3d(0.0, 0.0, 2.0);
  ASSERT_TRUE(waitFor([&] {
    for (int i = 0; i < 5; ++i) (void)right.write(c);
    return feedback.takeAll() > 0;
  }));
  const RemoteFeedbackMsg& f = feedback.got.back();
  EXPECT_EQ(f.hand, 1);
  EXPECT_EQ(f.link, static_cast<std::uint8_t>(RemoteLink::kLive));
  EXPECT_TRUE(f.enabled);
  EXPECT_DOUBLE_EQ(f.force_D[2], 2.0);
  EXPECT_EQ(f.states_refused, 3u);
  link.stop();
  dds_delete(writer);
}

}  // namespace
}  // namespace bimanual::firmware
