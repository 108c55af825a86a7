// Every executable refuses a bad command line the same way (cli::Args, cli::values): exit status
// 2, a first line on stderr "<tool>: <the flag and why>", then its usage text; --help prints the
// usage on stdout and exits 0. The refusal comes before any DDS participant: CYCLONEDDS_URI names
// a file that does not exist, so a tool that joined DDS first would say so (Cyclone's "can't open
// configuration file") and fail otherwise. Each run's working directory is the test's own
// temporary directory, which must stay empty: a refused command line writes nothing.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "process_helpers.hpp"
#include "temp_dir.hpp"

namespace bimanual::test {
namespace {

struct Case {
  const char* tool;  // a key of kTools
  std::vector<std::string> args;
  std::string says;  // what follows "<tool>: " on the first line of stderr
};

struct Tool {
  const char* name;
  const char* path;
};

const Tool kTools[] = {
    {"bimanual_fw", BIMANUAL_FW},
    {"bimanual_model", BIMANUAL_MODEL},
    {"bimanual_teleop", BIMANUAL_TELEOP},
    {"bimanual_can_emulator", BIMANUAL_CAN_EMULATOR},
    {"bimanual_station", BIMANUAL_STATION},
    {"bimanual_record", BIMANUAL_RECORD},
    {"bimanual_can_decode", BIMANUAL_CAN_DECODE},
    {"bimanual_latency", BIMANUAL_LATENCY},
    {"bimanual_console", BIMANUAL_CONSOLE},
};

std::string pathOf(const std::string& tool) {
  for (const Tool& t : kTools) {
    if (tool == t.name) return t.path;
  }
  ADD_FAILURE() << "no tool " << tool;
  return "/bin/false";
}

std::string quoted(const std::string& word) {
  std::string q = "'";
  for (char c : word) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs `tool args` in `dir` without a usable DDS configuration; `out` gets stdout or stderr.
int run(const TempDir& dir, const std::string& tool, const std::vector<std::string>& args,
        bool want_stderr, std::string& out) {
  std::string cmd = "cd " + quoted(dir.path()) +
                    " && CYCLONEDDS_URI=file:///nonexistent/bimanual_no_dds.xml " +
                    quoted(pathOf(tool));
  for (const std::string& a : args) cmd += " " + quoted(a);
  cmd += want_stderr ? " 2>&1 >/dev/null" : " 2>/dev/null";
  return runCommand(cmd, out);
}

// For each tool: an unknown flag, a repeated one, one without its value, and for its numeric
// flags a value that is not a number and one out of range.
const std::vector<Case>& cases() {
  static const std::vector<Case> all = {
      {"bimanual_fw", {"--speed", "2"}, "unknown option '--speed'"},
      {"bimanual_fw", {"--fast", "--fast"}, "--fast is given twice"},
      {"bimanual_fw", {"--domain", "1", "--domain", "2"}, "--domain is given twice"},
      {"bimanual_fw", {"--summary"}, "--summary needs a value"},
      {"bimanual_fw", {"--duration", "abc"}, "--duration: 'abc' is not a number"},
      {"bimanual_fw", {"--duration", "-1"}, "--duration: '-1' must be > 0 s"},
      {"bimanual_fw", {"--domain", "231"}, "--domain: '231' must be a whole number in [0, 230]"},

      {"bimanual_model", {"--frobnicate", "1"}, "unknown option '--frobnicate'"},
      {"bimanual_model", {"--tip", "a", "--tip", "b"}, "--tip is given twice"},
      {"bimanual_model", {"--urdf"}, "--urdf needs a value"},
      {"bimanual_model", {"--urdf", "x.urdf", "--q", "0 0 zero 0 0 0 0"}, "--q: 'zero' is not a"},
      {"bimanual_model",
       {"--urdf", "x.urdf", "--q", "0 0 0 0 0 0 0", "--gravity", "0,0,-981"},
       "--gravity: '-981' must be in [-100, 100]"},

      {"bimanual_teleop", {"--speed", "1", "reset"}, "unknown option '--speed'"},
      {"bimanual_teleop", {"--no-ack", "--no-ack", "reset"}, "--no-ack is given twice"},
      {"bimanual_teleop",
       {"--identity", "a", "--identity", "b", "reset"},
       "--identity is given twice"},
      {"bimanual_teleop", {"reset", "--wait"}, "--wait needs a value"},
      {"bimanual_teleop", {"--wait", "x", "reset"}, "--wait: 'x' is not a number"},
      {"bimanual_teleop", {"--wait", "4000", "reset"}, "--wait: '4000' must be in [0, 3600]"},
      {"bimanual_teleop", {"--domain", "-1", "reset"}, "--domain: '-1' must be a whole number"},

      {"bimanual_can_emulator", {"--speed", "1"}, "unknown option '--speed'"},
      {"bimanual_can_emulator", {"--node", "1", "--node", "2"}, "--node is given twice"},
      {"bimanual_can_emulator", {"--duration"}, "--duration needs a value"},
      {"bimanual_can_emulator", {"--node", "abc"}, "--node: 'abc' is not a whole number"},
      {"bimanual_can_emulator", {"--node", "16"}, "--node: '16' must be a whole number in [0, 15]"},
      {"bimanual_can_emulator", {"--delay", "1:x"}, "--delay: 'x' is not a whole number"},
      {"bimanual_can_emulator", {"--drop-pct", "101"}, "--drop-pct: '101' must be in [0, 100]"},
      {"bimanual_can_emulator", {"--idle-exit", "0"}, "--idle-exit: '0' must be > 0 s"},

      {"bimanual_station", {"--scenario", "x.yaml", "--warp", "9"}, "unknown option '--warp'"},
      {"bimanual_station", {"--csv", "a", "--csv", "b"}, "--csv is given twice"},
      {"bimanual_station", {"--system", "a.yaml", "--system", "b.yaml"}, "--system is given twice"},
      {"bimanual_station", {"--scenario", "x.yaml", "--rate"}, "--rate needs a value"},
      {"bimanual_station", {"--scenario", "x.yaml", "--rate", "fast"}, "--rate: 'fast' is not a"},
      {"bimanual_station", {"--scenario", "x.yaml", "--rate", "0"}, "--rate: '0' must be in [1,"},

      {"bimanual_record", {"--speed"}, "unknown option '--speed'"},
      {"bimanual_record", {"extra"}, "unexpected argument 'extra'"},
      {"bimanual_record", {"--quiet", "--quiet"}, "--quiet is given twice"},
      {"bimanual_record", {"--out"}, "--out needs a value"},
      {"bimanual_record", {"--duration", "abc"}, "--duration: 'abc' is not a number"},
      {"bimanual_record", {"--duration", "1e6"}, "--duration: '1e6' must be <= 86400 s"},
      {"bimanual_record", {"--topics", "arm,events"}, "--topics: 'arm' is not a topic"},

      {"bimanual_can_decode", {"--speed", "x.log"}, "unknown option '--speed'"},
      {"bimanual_can_decode", {"--summary", "--summary", "x.log"}, "--summary is given twice"},
      {"bimanual_can_decode", {"--example"}, "--example needs a value"},
      {"bimanual_can_decode",
       {"--example", "arm_command", "abc"},
       "SEQ: 'abc' is not a whole number"},
      {"bimanual_can_decode",
       {"--example", "arm_command", "1", "16"},
       "NODE: '16' must be a whole number in [0, 15]"},

      {"bimanual_latency", {"--speed"}, "unknown option '--speed'"},
      {"bimanual_latency", {"--cpu", "0", "--cpu", "1"}, "--cpu is given twice"},
      {"bimanual_latency", {"--loops"}, "--loops needs a value"},
      {"bimanual_latency", {"--interval", "abc"}, "--interval: 'abc' is not a whole number"},
      {"bimanual_latency", {"--priority", "100"}, "--priority: '100' must be a whole number in"},

      {"bimanual_console", {"--scenario", "x.yaml", "--speed"}, "unknown option '--speed'"},
      {"bimanual_console", {"--port", "1", "--port", "2"}, "--port is given twice"},
      {"bimanual_console", {"--scenario", "x.yaml", "--rate"}, "--rate needs a value"},
      {"bimanual_console",
       {"--scenario", "x.yaml", "--port", "http"},
       "--port: 'http' is not a whole number"},
      {"bimanual_console",
       {"--scenario", "x.yaml", "--port", "70000"},
       "--port: '70000' must be a whole number in [0, 65535]"},
  };
  return all;
}

std::string described(const Case& c) {
  std::string s = c.tool;
  for (const std::string& a : c.args) s += " " + a;
  return s;
}

TEST(EveryTool, BadFlagsAreRefusedNamingTheFlagBeforeDds) {
  const TempDir dir("cli_every_tool");
  for (const Case& c : cases()) {
    SCOPED_TRACE(described(c));
    std::string err;
    EXPECT_EQ(run(dir, c.tool, c.args, true, err), 2) << err;
    const std::string first = err.substr(0, err.find('\n'));
    EXPECT_EQ(first.rfind(std::string(c.tool) + ": " + c.says, 0), 0u) << err;
    EXPECT_NE(err.find(std::string("usage: ") + c.tool), std::string::npos) << err;
    EXPECT_EQ(err.find("can't open configuration file"), std::string::npos) << err;
    EXPECT_TRUE(std::filesystem::is_empty(dir.path())) << "it wrote into its working directory";
  }
}

TEST(EveryTool, EveryToolHasCasesOfEachKind) {
  for (const Tool& t : kTools) {
    bool unknown = false, twice = false, missing = false;
    for (const Case& c : cases()) {
      if (c.tool != std::string(t.name)) continue;
      unknown = unknown || c.says.find("unknown option") != std::string::npos;
      twice = twice || c.says.find("is given twice") != std::string::npos;
      missing = missing || c.says.find("needs a value") != std::string::npos;
    }
    EXPECT_TRUE(unknown && twice && missing) << t.name;
  }
}

TEST(EveryTool, HelpPrintsTheUsageAndSucceeds) {
  const TempDir dir("cli_every_tool_help");
  for (const Tool& t : kTools) {
    for (const char* help : {"--help", "-h"}) {
      SCOPED_TRACE(std::string(t.name) + " " + help);
      std::string out;
      EXPECT_EQ(run(dir, t.name, {help}, false, out), 0);
      EXPECT_EQ(out.rfind(std::string("usage: ") + t.name, 0), 0u) << out;
    }
  }
}

}  // namespace
}  // namespace bimanual::test
