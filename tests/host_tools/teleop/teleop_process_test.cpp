// bimanual_teleop (separate process) against the real CommandSubscriber (this process): accepted
// commands reach the RT-side ring, rejected ones come back with their reason and exit status 1,
// and malformed command lines never reach DDS (exit status 2). Label dds.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "bimanual/firmware/telemetry/commands_subscriber.hpp"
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

TEST(TeleopProcess, CommandsFromTheTerminalAreValidatedByTheController) {
  unsetenv("CYCLONEDDS_URI");
  DdsOptions options;
  options.domain_id = 124;
  DdsParticipant participant(options);
  CommandSubscriber sub(participant, CommandSubscriberConfig{});
  sub.start();
  std::string out;

  EXPECT_EQ(runTeleop({"mode", "bimanual"}, &out), 0) << out;
  EXPECT_NE(out.find("accepted"), std::string::npos) << out;
  EXPECT_EQ(runTeleop({"reset"}, &out), 0) << out;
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
  Command c;
  std::vector<Command> accepted;
  while (sub.popAccepted(c)) accepted.push_back(c);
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
