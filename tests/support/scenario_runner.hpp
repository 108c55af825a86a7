// Runs bimanual_fw on a shipped scenario (config/scenarios/NAME.yaml) in --fast mode and returns
// its summary JSON, for the scenario tests; every file of a run lives in the run's own TempDir.
// BIMANUAL_FW and BIMANUAL_SCENARIO_DIR come from CMake.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "temp_dir.hpp"
#include "test_paths.hpp"

namespace bimanual::test {

using nlohmann::json;

// Runs bimanual_fw --fast on a scenario file, its summary and output in `dir`; fails the calling
// test (showing the output) on a non-zero exit or a missing summary.
inline json runScenarioFile(const std::string& file, const TempDir& dir,
                            const std::string& extra_args) {
  const std::string summary = dir.file("summary.json");
  const std::string output = dir.file("out.txt");
  const std::string cmd = std::string(BIMANUAL_FW) + " --backend sim --scenario " + file +
                          " --fast --summary " + summary + " " + extra_args + " > " + output +
                          " 2>&1";
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(rc, 0) << cmd << "\n" << readText(output);
  std::ifstream in(summary);
  json j = json::parse(in, nullptr, /*allow_exceptions=*/false);
  EXPECT_FALSE(j.is_discarded()) << "no summary from " << cmd;
  return j;
}

// A shipped scenario (config/scenarios/NAME.yaml).
inline json runScenario(const std::string& scenario, const std::string& extra_args) {
  const TempDir dir("scenario");
  return runScenarioFile(std::string(BIMANUAL_SCENARIO_DIR) + "/" + scenario + ".yaml", dir,
                         extra_args);
}

// Runs bimanual_fw on a variant of a shipped scenario: each line that starts with (indentation
// included) the first of a pair is replaced by the second; relative paths (system, scripts) are
// made absolute. Fails the calling test on a non-zero exit, a missing summary or an unused edit.
inline json runVariant(const std::string& scenario,
                       const std::vector<std::pair<std::string, std::string>>& edits,
                       const std::string& extra_args = "") {
  const TempDir dir("variant");
  const std::string dir_s = BIMANUAL_SCENARIO_DIR;
  std::ifstream in(dir_s + "/" + scenario + ".yaml");
  std::ostringstream out;
  std::vector<bool> used(edits.size(), false);
  for (std::string line; std::getline(in, line);) {
    for (std::size_t i = 0; i < edits.size(); ++i) {
      if (line.rfind(edits[i].first, 0) == 0) {
        line = edits[i].second;
        used[i] = true;
      }
    }
    if (line.rfind("system: ", 0) == 0) line = "system: " + dir_s + "/../bimanual.yaml";
    if (line.rfind("remote_operator: ", 0) == 0) line.insert(17, dir_s + "/");
    out << line << "\n";
  }
  for (std::size_t i = 0; i < edits.size(); ++i) {
    EXPECT_TRUE(used[i]) << "no line starts with '" << edits[i].first << "' in " << scenario;
  }
  const std::string file = dir.file(scenario + "_variant.yaml");
  std::ofstream(file) << out.str();
  return runScenarioFile(file, dir, extra_args);
}

// Runs bimanual_fw on a scenario file with `yaml` as its text; returns what it printed, and fails
// the calling test if it did not exit with an error.
inline std::string runRejected(const std::string& name, const std::string& yaml) {
  const TempDir dir("scenario");
  const std::string file = dir.file(name + ".yaml");
  std::ofstream(file) << yaml;
  const std::string out = dir.file(name + ".out");
  const std::string cmd =
      std::string(BIMANUAL_FW) + " --backend sim --scenario " + file + " --fast > " + out + " 2>&1";
  EXPECT_NE(std::system(cmd.c_str()), 0) << cmd;
  return readText(out);
}

// The start of a scenario file that names the shipped system configuration.
inline std::string scenarioHeader() {
  return std::string("name: broken\nduration_s: 1\nsystem: ") + BIMANUAL_SCENARIO_DIR +
         "/../bimanual.yaml\n";
}

// The summary without its wall-clock measurements, which differ from run to run.
inline json withoutWallClock(json j) {
  for (const char* key : {"cycle_time_us", "seiko_time_us", "overruns"}) j.erase(key);
  return j;
}

}  // namespace bimanual::test
