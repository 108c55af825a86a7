// bimanual_teleop (separate process) against the real CommandSubscriber (this process): accepted
// commands reach the RT-side ring, rejected ones come back with their reason and exit status 1,
// and malformed command lines never reach DDS (exit status 2). A stand-in for the loop answers
// mode requests with the event the loop publishes: one taken (exit 0), one refused (exit 1, with
// the loop's reason). Label dds.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "bimanual/firmware/telemetry/commands_subscriber.hpp"
#include "bimanual/firmware/telemetry/telemetry_dds.hpp"
#include "bimanual_msgs.h"
#include "process_helpers.hpp"
#include "temp_dir.hpp"

namespace bimanual::firmware {
namespace {

using bimanual::test::readText;
using bimanual::test::spawnProcess;
using bimanual::test::waitProcess;

const std::string kTeleop = BIMANUAL_TELEOP_EXE;

int runTeleop(const std::vector<std::string>& words, std::string* output) {
  std::vector<std::string> argv = {kTeleop, "--domain", "124", "--wait", "10"};
  argv.insert(argv.end(), words.begin(), words.end());
  const bimanual::test::TempDir dir("teleop");
  const std::string out = dir.file("teleop.out");
  const int rc = waitProcess(spawnProcess(argv, out));
  *output = readText(out);
  return rc;
}

// What the loop does with the accepted commands, as far as the station can see: a mode switch is
// taken, a reset (nothing is latched) is refused; each answered by an event carrying its seq.
class LoopStandIn {
 public:
  LoopStandIn(DdsParticipant& participant, CommandSubscriber& sub) : sub_(sub) {
    dds_qos_t* qos = makeEventQos();
    const dds_entity_t topic =
        createTopic(participant.handle(), &bimanual_msgs_msg_dds__Event__desc, topics::kEvents);
    writer_ = ddsCheck(dds_create_writer(participant.handle(), topic, qos, nullptr), "writer");
    dds_delete_qos(qos);
    thread_ = std::thread([this] { run(); });
  }
  ~LoopStandIn() {
    running_ = false;
    thread_.join();
  }
  std::vector<Command> taken() {
    std::lock_guard<std::mutex> lock(mutex_);
    return taken_;
  }

 private:
  void run() {
    Command c;
    while (running_) {
      while (sub_.popAccepted(c)) answer(c);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  void answer(const Command& c) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      taken_.push_back(c);
    }
    const bool reset = c.kind == static_cast<std::uint8_t>(CommandKind::kReset);
    if (!reset && c.kind != static_cast<std::uint8_t>(CommandKind::kModeSwitch)) return;
    bimanual_msgs_msg_dds__Event_ e{};
    e.command_seq = c.seq;
    e.severity = reset ? 1 : 0;
    std::strcpy(e.text, reset ? "request reset refused: not allowed in idle (from there: teleop)"
                              : "request bimanual accepted");
    ddsCheck(dds_write(writer_, &e), "dds_write");
  }

  CommandSubscriber& sub_;
  dds_entity_t writer_ = 0;
  std::atomic<bool> running_{true};
  std::mutex mutex_;
  std::vector<Command> taken_;
  std::thread thread_;
};

TEST(TeleopProcess, CommandsFromTheTerminalAreValidatedByTheController) {
  unsetenv("CYCLONEDDS_URI");
  DdsOptions options;
  options.domain_id = 124;
  DdsParticipant participant(options);
  CommandSubscriber sub(participant, CommandSubscriberConfig{});
  sub.start();
  LoopStandIn loop(participant, sub);
  std::string out;

  EXPECT_EQ(runTeleop({"mode", "bimanual"}, &out), 0) << out;
  EXPECT_NE(out.find("controller: request bimanual accepted"), std::string::npos) << out;
  // Valid, so the validator passes it, but the loop refuses it: exit 1 with the loop's reason.
  EXPECT_EQ(runTeleop({"reset"}, &out), 1) << out;
  EXPECT_NE(out.find("accepted: "), std::string::npos) << out;
  EXPECT_NE(out.find("controller: request reset refused: not allowed in idle"), std::string::npos)
      << out;
  EXPECT_EQ(runTeleop({"target", "0.5", "0.1", "0.4", "1", "0", "0", "0"}, &out), 0) << out;
  EXPECT_EQ(runTeleop({"hand", "right", "0.5", "-0.2", "0.4", "0", "1", "0", "0"}, &out), 0) << out;
  EXPECT_EQ(runTeleop({"modes", "left", "pose", "twist"}, &out), 0) << out;

  // NaN passes the command line on purpose: the controller must be the one that rejects it.
  EXPECT_EQ(runTeleop({"target", "nan", "0", "0.4", "1", "0", "0", "0"}, &out), 1) << out;
  EXPECT_NE(out.find(rejectReasonText(RejectReason::kNonFinite)), std::string::npos) << out;
  EXPECT_EQ(runTeleop({"target", "5", "0", "0.4", "1", "0", "0", "0"}, &out), 1) << out;
  EXPECT_NE(out.find(rejectReasonText(RejectReason::kPositionOutOfRange)), std::string::npos);
  EXPECT_EQ(runTeleop({"mode", "fault"}, &out), 1) << out;
  EXPECT_NE(out.find(rejectReasonText(RejectReason::kModeNotRequestable)), std::string::npos);

  // Malformed command lines are refused locally and name what is wrong.
  EXPECT_EQ(runTeleop({"mode", "warp"}, &out), 2);
  EXPECT_NE(out.find("unknown mode 'warp'"), std::string::npos) << out;
  EXPECT_EQ(runTeleop({"target", "1", "2"}, &out), 2);
  EXPECT_NE(out.find("x y z qw qx qy qz"), std::string::npos) << out;
  EXPECT_EQ(runTeleop({"modes", "left", "pose", "velocity"}, &out), 2);
  EXPECT_NE(out.find("translation mode must be pose or twist, not 'velocity'"), std::string::npos)
      << out;

  sub.stop();
  const std::vector<Command> accepted = loop.taken();
  ASSERT_EQ(accepted.size(), 5u);
  EXPECT_EQ(accepted[0].kind, static_cast<std::uint8_t>(CommandKind::kModeSwitch));
  EXPECT_EQ(accepted[0].mode, static_cast<std::uint8_t>(Mode::kBimanual));
  EXPECT_EQ(accepted[1].kind, static_cast<std::uint8_t>(CommandKind::kReset));
  EXPECT_DOUBLE_EQ(accepted[2].position_W[1], 0.1);
  EXPECT_EQ(accepted[3].hand, static_cast<std::uint8_t>(Hand::kRight));
  EXPECT_EQ(accepted[4].kind, static_cast<std::uint8_t>(CommandKind::kCommandModes));
  EXPECT_EQ(accepted[4].hand, static_cast<std::uint8_t>(Hand::kLeft));
  EXPECT_EQ(accepted[4].mode, kTranslationTwist);
  EXPECT_EQ(sub.report().counters.rejected, 3u);
}

}  // namespace
}  // namespace bimanual::firmware
