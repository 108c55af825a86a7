// Separate-process DDS tests (label dds): our publisher stack in one process, our bimanual_record
// and Cyclone's own ddsperf as independent subscribers/peers in others, and a stalled subscriber.
// No timing asserts: counts, drops and accounting only; timings are printed for the report.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <thread>

#include "process_helpers.hpp"
#include "temp_dir.hpp"

namespace bimanual::test {
namespace {

const std::string kRecord = BIMANUAL_RECORD_EXE;
const std::string kPublisher = TELEMETRY_TEST_PUBLISHER_EXE;
const std::string kStallPeer = TELEMETRY_STALL_PEER_EXE;
const std::string kDdsperf = DDSPERF_EXE;
const std::string kLoopbackXml =
    std::string(BIMANUAL_SOURCE_DIR) + "/config/cyclonedds-loopback.xml";

struct CycleCheck {
  std::size_t duplicates = 0;
  std::size_t out_of_order = 0;
};

// Per-arm cycle numbers (field 1 = cycle, 3 = arm in arm_state.csv) must strictly increase.
CycleCheck checkArmCycles(const std::vector<std::string>& rows) {
  CycleCheck out;
  long long last[2] = {-1, -1};
  std::set<std::pair<int, long long>> seen;
  for (const std::string& row : rows) {
    const long long cycle = std::stoll(csvField(row, 1));
    const int arm = std::stoi(csvField(row, 3));
    if (!seen.insert({arm, cycle}).second) ++out.duplicates;
    if (cycle <= last[arm]) ++out.out_of_order;
    last[arm] = cycle;
  }
  return out;
}

void expectNear(std::size_t got, double expected, double tolerance, const char* what) {
  EXPECT_GE(static_cast<double>(got), expected * (1.0 - tolerance)) << what;
  EXPECT_LE(static_cast<double>(got), expected) << what << " (more than published)";
}

TEST(TelemetryProcesses, RecordInAnotherProcessReceivesTelemetryAtTheConfiguredRate) {
  unsetenv("CYCLONEDDS_URI");
  const TempDir tmp("record");
  const std::string& dir = tmp.path();
  // 500 Hz for 2 s, topics decimated 1/2/5/10: 2000 arm rows (2 arms), 500, 200, 100.
  const pid_t record =
      spawnProcess({kRecord, "--domain", "120", "--out", dir, "--duration", "6", "--quiet"},
                   dir + "/record.out");
  const pid_t pub =
      spawnProcess({kPublisher, "--domain", "120", "--rate", "500", "--duration", "2",
                    "--decimation", "1,2,5,10", "--wait-subscribers", "1", "--events", "3"},
                   dir + "/publisher.out");
  ASSERT_EQ(waitProcess(pub), 0) << readText(dir + "/publisher.out");
  ASSERT_EQ(waitProcess(record), 0) << readText(dir + "/record.out");
  const auto stats = parseStats(readText(dir + "/publisher.out"), "stats");
  std::printf("publisher: %s", readText(dir + "/publisher.out").c_str());
  EXPECT_EQ(stats.at("offered"), 1000);
  EXPECT_EQ(stats.at("dropped"), 0);
  EXPECT_GE(stats.at("matched"), 1);

  const auto arm = csvRows(dir + "/arm_state.csv");
  expectNear(arm.size(), 2000, 0.02, "arm_state rows");
  expectNear(csvRows(dir + "/object_state.csv").size(), 500, 0.02, "object_state rows");
  expectNear(csvRows(dir + "/seiko_status.csv").size(), 200, 0.02, "seiko_status rows");
  expectNear(csvRows(dir + "/loop_stats.csv").size(), 100, 0.02, "loop_stats rows");
  EXPECT_EQ(csvRows(dir + "/events.csv").size(), 3u);
  const CycleCheck check = checkArmCycles(arm);
  EXPECT_EQ(check.duplicates, 0u);
  EXPECT_EQ(check.out_of_order, 0u);
  if (arm.size() > 2) {
    const double t0 = std::stod(csvField(arm.front(), 0));
    const double t1 = std::stod(csvField(arm.back(), 0));
    std::printf(
        "record: %zu arm_state rows, receive rate %.1f samples/s per arm (configured 500)\n",
        arm.size(), static_cast<double>(arm.size() / 2 - 1) / ((t1 - t0) * 1e-9));
  }
}

// A subscriber that never takes (and then freezes with SIGSTOP) must not change what the producer
// (the RT loop's side) does: every cycle still pushes and returns; whatever the stalled path costs
// shows up as counted drops, never as a blocked push. Timings are printed side by side, not
// asserted.
TEST(TelemetryProcesses, StalledSubscriberDoesNotBlockTheProducer) {
  unsetenv("CYCLONEDDS_URI");
  const TempDir tmp("stall");
  const std::string& dir = tmp.path();
  const pid_t base = spawnProcess(
      {kPublisher, "--domain", "121", "--rate", "1000", "--duration", "2"}, dir + "/baseline.out");
  ASSERT_EQ(waitProcess(base), 0) << readText(dir + "/baseline.out");
  const pid_t peer =
      spawnProcess({kStallPeer, "--domain", "122", "--duration", "20"}, dir + "/peer.out");
  const pid_t pub = spawnProcess({kPublisher, "--domain", "122", "--rate", "1000", "--duration",
                                  "2", "--wait-subscribers", "1"},
                                 dir + "/stalled.out");
  // Midway the peer also freezes entirely (no more acks or heartbeat answers from it).
  std::this_thread::sleep_for(std::chrono::milliseconds(1200));
  kill(peer, SIGSTOP);
  const int pub_rc = waitProcess(pub);
  kill(peer, SIGCONT);
  kill(peer, SIGTERM);
  waitProcess(peer);
  ASSERT_EQ(pub_rc, 0) << readText(dir + "/stalled.out");
  const auto a = parseStats(readText(dir + "/baseline.out"), "stats");
  const auto b = parseStats(readText(dir + "/stalled.out"), "stats");
  std::printf("no subscriber     : %s", readText(dir + "/baseline.out").c_str());
  std::printf("stalled subscriber: %s", readText(dir + "/stalled.out").c_str());
  EXPECT_GE(b.at("matched"), 1) << "the stalled peer never matched: the test would prove nothing";
  for (const auto* s : {&a, &b}) {
    // Every one of the 2000 cycles ran its push and got an answer (nothing waited forever).
    EXPECT_EQ(s->at("offered"), 2000);
    // Every offered sample is accounted for: published-bound, skipped by decimation, or dropped.
    EXPECT_EQ(s->at("pushed") + s->at("skipped") + s->at("dropped"), s->at("offered"));
    // What the ring accepted was drained by the publisher thread, not left for the loop to wait on.
    EXPECT_EQ(s->at("drained"), s->at("pushed"));
  }
  EXPECT_GT(b.at("writes"), 0);
}

// Cyclone's own ddsperf as an independent peer on the same loopback configuration and domain:
// its 1 kHz pub/sub must lose nothing while our telemetry flows, and our recorder must still get
// everything.
TEST(TelemetryProcesses, DdsperfPeerOnTheSameLoopbackDomain) {
  ASSERT_TRUE(std::filesystem::exists(kDdsperf)) << "ddsperf (cyclonedds-tools) not found";
  const TempDir tmp("ddsperf");
  const std::string& dir = tmp.path();
  setenv("CYCLONEDDS_URI", ("file://" + kLoopbackXml).c_str(), 1);
  const pid_t sub =
      spawnProcess({kDdsperf, "-i", "123", "-D", "5", "-Qminmatch:1", "-Qsamples:2500", "sub"},
                   dir + "/ddsperf_sub.out");
  const pid_t pub = spawnProcess({kDdsperf, "-i", "123", "-D", "5", "pub", "1kHz", "size", "512"},
                                 dir + "/ddsperf_pub.out");
  const pid_t record =
      spawnProcess({kRecord, "--domain", "123", "--out", dir, "--duration", "5", "--quiet"},
                   dir + "/record.out");
  const pid_t ours = spawnProcess({kPublisher, "--domain", "123", "--rate", "1000", "--duration",
                                   "2", "--decimation", "1,0,0,10", "--wait-subscribers", "1"},
                                  dir + "/publisher.out");
  const int ours_rc = waitProcess(ours);
  const int record_rc = waitProcess(record);
  const int pub_rc = waitProcess(pub);
  const int sub_rc = waitProcess(sub);
  unsetenv("CYCLONEDDS_URI");
  std::printf("ddsperf sub (last lines):\n%s\n",
              readText(dir + "/ddsperf_sub.out")
                  .substr(readText(dir + "/ddsperf_sub.out").size() > 600
                              ? readText(dir + "/ddsperf_sub.out").size() - 600
                              : 0)
                  .c_str());
  EXPECT_EQ(sub_rc, 0) << "ddsperf sub reported loss or too few samples/peers:\n"
                       << readText(dir + "/ddsperf_sub.out");
  EXPECT_EQ(pub_rc, 0) << readText(dir + "/ddsperf_pub.out");
  ASSERT_EQ(ours_rc, 0) << readText(dir + "/publisher.out");
  ASSERT_EQ(record_rc, 0) << readText(dir + "/record.out");
  const auto stats = parseStats(readText(dir + "/publisher.out"), "stats");
  EXPECT_EQ(stats.at("dropped"), 0);
  expectNear(csvRows(dir + "/arm_state.csv").size(), 4000, 0.02, "arm_state rows beside ddsperf");
  expectNear(csvRows(dir + "/loop_stats.csv").size(), 200, 0.02, "loop_stats rows beside ddsperf");
}

}  // namespace
}  // namespace bimanual::test
