#include "options.hpp"

#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <vector>

#include "bimanual/firmware/cli/args.hpp"
#include "bimanual/firmware/cli/values.hpp"

namespace bimanual::firmware {
namespace {

constexpr const char* kUsage =
    "usage: bimanual_fw --backend sim|can --scenario FILE [--fast] [--no-seiko]\n"
    "                   [--summary OUT.json] [--csv DIR] [--seed N] [--duration S]\n"
    "                   [--dds] [--domain N] [--dds-config FILE] [--security DIR] [--identity "
    "NAME]\n"
    "                   [--interfaces LEFT_ARM,RIGHT_ARM,LEFT_HAPTIC,RIGHT_HAPTIC]\n"
    "                   [--overrun-cycles N] [--haptic local|dds]\n"
    "  --backend sim: the ODE world, stepped in lockstep after each cycle (--fast: no waiting)\n"
    "  --backend can: CAN FD devices on SocketCAN (default can0,can1,can2,can3; one\n"
    "  name = all four on it), real time only (no --fast)\n"
    "  --seed N: the scenario's random seed (0..2^53); --duration S: seconds (> 0)\n"
    "  --overrun-cycles N: consecutive missed deadlines before the fault (1..1000000; default:\n"
    "  the system configuration's safety.overrun_cycles; for a guest whose timer is late)\n"
    "  --dds: telemetry and commands over DDS; --domain N (0..230), --dds-config FILE (a file\n"
    "  or XML; default: CYCLONEDDS_URI, else loopback only) and the security flags imply it\n"
    "  --haptic dds: the remote operator's devices come over DDS (bimanual_console's handles,\n"
    "  rt/bimanual/remote_device) instead of the backend's (local, the default; the scenario's\n"
    "  scripted remote operator); needs --dds and real time (no --fast)\n"
    "  --security DIR: DDS Security from this site folder (toolchain/security.sh) instead of the\n"
    "  system configuration's security.directory; --identity NAME: the identity in it (default\n"
    "  controller). A secured system has no unsecured fallback (docs/security.md)\n";

[[noreturn]] void usage(const std::string& error) {
  if (error.empty()) {
    std::fputs(kUsage, stdout);
    std::exit(0);
  }
  std::fprintf(stderr, "bimanual_fw: %s\n%s", error.c_str(), kUsage);
  std::exit(2);
}

void check(FwOptions& o, const std::string& backend) {
  if (backend == "sim") {
    o.run.backend = Backend::kSim;
  } else if (backend == "can") {
    o.run.backend = Backend::kCan;
  } else {
    usage("--backend '" + backend + "' is not available in this build (sim, can)");
  }
  if (o.scenario.empty()) usage("--scenario FILE is required");
  if (o.remote_haptics && !o.dds) usage("--haptic dds needs --dds (the devices come over DDS)");
  if (o.remote_haptics && o.fast) {
    usage("--haptic dds runs in real time: an operator at a station cannot keep up with --fast");
  }
  if (o.run.backend == Backend::kCan && o.fast) {
    usage("--fast needs a plant stepped in lockstep (--backend sim); CAN devices run in real time");
  }
}

const std::vector<cli::Flag> kFwFlags = cli::withFlags({{"--backend", true},
                                                        {"--scenario", true},
                                                        {"--fast", false},
                                                        {"--no-seiko", false},
                                                        {"--summary", true},
                                                        {"--csv", true},
                                                        {"--seed", true},
                                                        {"--duration", true},
                                                        {"--dds", false},
                                                        {"--interfaces", true},
                                                        {"--haptic", true},
                                                        {"--overrun-cycles", true}},
                                                       kDdsFlags);

void readRunFlags(const cli::Args& args, FwOptions& o) {
  o.scenario = args.value("--scenario");
  o.fast = args.has("--fast");
  o.run.seiko_enabled = !args.has("--no-seiko");
  o.summary = args.value("--summary");
  o.csv_dir = args.value("--csv");
  o.run.csv = args.has("--csv");
  if (args.has("--seed")) {
    o.seed = static_cast<std::uint64_t>(cli::integer("--seed", args.value("--seed"), 0, 1LL << 53));
  }
  if (args.has("--duration")) {  // no upper bound: a --fast run may simulate days
    o.duration = cli::duration("--duration", args.value("--duration"),
                               std::numeric_limits<double>::infinity());
  }
  if (args.has("--overrun-cycles")) {
    o.overrun_cycles = static_cast<int>(
        cli::integer("--overrun-cycles", args.value("--overrun-cycles"), 1, 1000000));
  }
}

void readDeviceFlags(const cli::Args& args, FwOptions& o) {
  if (args.has("--interfaces")) {
    try {
      o.run.can.interfaces = parseCanInterfaces(args.value("--interfaces"));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("--interfaces: ") + e.what());
    }
  }
  const std::string haptic = args.value("--haptic", "local");
  if (haptic != "local" && haptic != "dds") {
    throw std::invalid_argument("--haptic: '" + haptic + "' is neither local nor dds");
  }
  o.remote_haptics = haptic == "dds";
}

// Throws std::invalid_argument naming the flag (cli::Args, cli::values); parseFwOptions prints it
// with the usage text.
void parseFlags(int argc, char** argv, FwOptions& o, std::string& backend) {
  const cli::Args args(argc, argv, kFwFlags);
  if (args.help()) usage("");
  if (args.has("--system")) {
    usage("--system: bimanual_fw takes the system configuration its scenario names");
  }
  backend = args.value("--backend", backend);
  readRunFlags(args, o);
  readDeviceFlags(args, o);
  o.dds = args.has("--dds") || hasDdsFlag(args);  // a DDS flag implies --dds
  o.dds_options = ddsOptionsFrom(args);
  // BIMANUAL_TRACE=N: the simulation's truth every N cycles on stderr (debugging; I/O in the loop).
  if (const char* trace = std::getenv("BIMANUAL_TRACE")) {
    o.run.trace_every = cli::integer("BIMANUAL_TRACE", trace, 0, 1LL << 40);
  }
}

}  // namespace

FwOptions parseFwOptions(int argc, char** argv) {
  FwOptions o;
  std::string backend = "sim";
  try {
    parseFlags(argc, argv, o, backend);
  } catch (const std::invalid_argument& e) {
    usage(e.what());
  }
  check(o, backend);
  return o;
}

}  // namespace bimanual::firmware
