// Runs bimanual_fw on a shipped scenario (config/scenarios/NAME.yaml) in --fast mode and returns
// its summary JSON, for the scenario tests. BIMANUAL_FW and BIMANUAL_SCENARIO_DIR come from CMake.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace bimanual::test {

using nlohmann::json;

inline std::string tempPath(const std::string& name) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir != nullptr ? dir : "/tmp") + "/bimanual_" + std::to_string(getpid()) +
         "_" + name;
}

// Fails the calling test on a non-zero exit or a missing summary.
inline json runScenario(const std::string& scenario, const std::string& extra_args) {
  const std::string summary = tempPath(scenario + ".json");
  const std::string cmd = std::string(BIMANUAL_FW) + " --backend sim --scenario " +
                          BIMANUAL_SCENARIO_DIR + "/" + scenario + ".yaml --fast --summary " +
                          summary + " " + extra_args + " > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(rc, 0) << cmd;
  std::ifstream in(summary);
  json j = json::parse(in, nullptr, /*allow_exceptions=*/false);
  std::remove(summary.c_str());
  EXPECT_FALSE(j.is_discarded()) << "no summary from " << cmd;
  return j;
}

// The summary without its wall-clock measurements, which differ from run to run.
inline json withoutWallClock(json j) {
  for (const char* key : {"cycle_time_us", "seiko_time_us", "overruns"}) j.erase(key);
  return j;
}

}  // namespace bimanual::test
