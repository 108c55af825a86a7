// bimanual_station (separate process) against the controller's side of the remote devices (this
// process: RemoteDeviceLink and two RemoteHaptic, read and written every 1 ms as the loop does):
// its handles' states arrive, the force written back reaches its handles and is reported with the
// round trip; without a controller it says so (exit 3); bad command lines and a scenario without
// an operator script are refused in words. Label dds.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "bimanual/firmware/telemetry/remote_device_link.hpp"
#include "process_helpers.hpp"
#include "temp_dir.hpp"
#include "test_paths.hpp"

namespace bimanual::firmware {
namespace {

using bimanual::test::readText;
using bimanual::test::sourcePath;
using bimanual::test::spawnProcess;
using bimanual::test::waitProcess;

const std::string kStation = BIMANUAL_STATION_EXE;
const std::string kScenario = sourcePath("config/scenarios/box_translation.yaml");

int runStation(const std::vector<std::string>& words, std::string* output) {
  std::vector<std::string> argv = {kStation, "--domain", "126"};
  argv.insert(argv.end(), words.begin(), words.end());
  const bimanual::test::TempDir dir("station");
  const std::string out = dir.file("station.out");
  const int rc = waitProcess(spawnProcess(argv, out));
  *output = readText(out);
  return rc;
}

TEST(StationProcess, HandlesReachTheControllerAndItsForcePushesThem) {
  unsetenv("CYCLONEDDS_URI");
  DdsOptions options;
  options.domain_id = 126;
  DdsParticipant participant(options);
  RemoteHaptic left(0, {}), right(1, {});
  for (RemoteHaptic* d : {&left, &right}) {
    ASSERT_TRUE(d->open().ok() && d->configure().ok() && d->start().ok());
  }
  RemoteDeviceLink link(participant, {&left, &right});
  link.start();
  const bimanual::test::TempDir dir("station");
  const std::string summary = dir.file("station.json");
  const pid_t pid = spawnProcess({kStation, "--domain", "126", "--scenario", kScenario,
                                  "--duration", "1.5", "--wait", "20", "--summary", summary},
                                 dir.file("station.out"));
  // The loop's part: every 1 ms read both devices and push the right handle with 1 N along +x.
  hal::HapticCommand push;
  push.enable = true;
  push.force = Eigen::Vector3d(1.0, 0.0, 0.0);
  std::optional<int> status;
  bool live = false;  // while the station runs
  for (int i = 0; i < 30000 && !status; ++i) {
    hal::HapticState s;
    (void)left.read(s);
    (void)right.read(s);
    (void)left.write(hal::HapticCommand{});
    (void)right.write(push);
    live = live || right.link() == RemoteLink::kLive;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (i % 100 == 0) status = bimanual::test::pollProcess(pid);
  }
  if (!status) status = waitProcess(pid);
  link.stop();
  ASSERT_EQ(*status, 0) << readText(dir.file("station.out"));
  const auto j = nlohmann::json::parse(readText(summary));
  EXPECT_GE(j["states_sent"].get<int>(), 2 * 1500);
  EXPECT_GT(j["feedback_received"].get<int>(), 100);
  EXPECT_NEAR(j["force_max_N"][1].get<double>(), 1.0, 1e-9) << "the force reached the handle";
  EXPECT_EQ(j["force_max_N"][0].get<double>(), 0.0);
  EXPECT_GT(j["round_trip_ms"]["p50"].get<double>(), 0.0);
  EXPECT_LT(j["round_trip_ms"]["p50"].get<double>(), 50.0) << "on one computer";
  EXPECT_GE(link.report().states_taken, 2000u);
  EXPECT_EQ(link.report().states_refused, 0u);
  EXPECT_TRUE(live);
  EXPECT_NE(readText(dir.file("station.out")).find("round trip (state -> its force)"),
            std::string::npos);
}

TEST(StationProcess, WithoutAControllerItSaysSo) {
  unsetenv("CYCLONEDDS_URI");
  std::string out;
  EXPECT_EQ(runStation({"--scenario", kScenario, "--wait", "0.5"}, &out), 3) << out;
  EXPECT_NE(out.find("no force feedback from a controller within 0.5 s on domain 126"),
            std::string::npos)
      << out;
}

TEST(StationProcess, BadCommandLinesAndScenariosAreRefusedInWords) {
  std::string out;
  EXPECT_EQ(runStation({}, &out), 2);
  EXPECT_NE(out.find("--scenario FILE is required"), std::string::npos) << out;
  EXPECT_EQ(runStation({"--scenario", kScenario, "--rate", "0"}, &out), 2);
  EXPECT_NE(out.find("--rate"), std::string::npos) << out;
  EXPECT_EQ(runStation({"--scenario", kScenario, "--warp", "9"}, &out), 2);
  EXPECT_NE(out.find("unknown option '--warp'"), std::string::npos) << out;

  // The shipped scenario without its operator script (and its system file by absolute path).
  const bimanual::test::TempDir dir("station");
  std::string text = readText(kScenario);
  text = std::regex_replace(text, std::regex("remote_operator: \\S+\\n"), "");
  text = std::regex_replace(text, std::regex("system: \\.\\./bimanual.yaml"),
                            "system: " + sourcePath("config/bimanual.yaml"));
  const std::string path = dir.file("no_operator.yaml");
  std::ofstream(path) << text;
  EXPECT_EQ(runStation({"--scenario", path}, &out), 1);
  EXPECT_NE(out.find("no_operator.yaml: the scenario has no remote_operator script"),
            std::string::npos)
      << out;
}

}  // namespace
}  // namespace bimanual::firmware
