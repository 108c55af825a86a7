#include "options.hpp"

#include <cstdio>
#include <cstdlib>
#include <set>
#include <stdexcept>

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
    "  --seed N: the scenario's random seed (>= 0); --duration S: seconds (> 0)\n"
    "  --overrun-cycles N: consecutive missed deadlines before the fault (default: the\n"
    "  system configuration's safety.overrun_cycles; for a guest whose timer is late)\n"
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

// Throws std::invalid_argument naming the flag (cli::values); parseFwOptions prints it with the
// usage text.
void parseFlags(int argc, char** argv, FwOptions& o, std::string& backend) {
  std::set<std::string> seen;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") usage("");
    if (!seen.insert(a).second) usage(a + " is given twice");
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(a + " needs a value");
      return argv[++i];
    };
    if (a == "--backend") {
      backend = value();
    } else if (a == "--scenario") {
      o.scenario = value();
    } else if (a == "--fast") {
      o.fast = true;
    } else if (a == "--no-seiko") {
      o.run.seiko_enabled = false;
    } else if (a == "--summary") {
      o.summary = value();
    } else if (a == "--csv") {
      o.csv_dir = value();
      o.run.csv = true;
    } else if (a == "--seed") {
      o.seed = static_cast<std::uint64_t>(cli::integer(a, value(), 0, 1LL << 53));
    } else if (a == "--duration") {
      const std::string text = value();
      o.duration = cli::number(a, text);
      if (!(*o.duration > 0.0)) throw std::invalid_argument(a + ": '" + text + "' must be > 0 s");
    } else if (a == "--dds") {
      o.dds = true;
    } else if (a == "--interfaces") {
      try {
        o.run.can.interfaces = parseCanInterfaces(value());
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string("--interfaces: ") + e.what());
      }
    } else if (a == "--haptic") {
      const std::string h = value();
      if (h != "local" && h != "dds") {
        throw std::invalid_argument(a + ": '" + h + "' is neither local nor dds");
      }
      o.remote_haptics = h == "dds";
    } else if (a == "--overrun-cycles") {
      o.overrun_cycles = static_cast<int>(cli::integer(a, value(), 1, 1000000));
    } else if (a == "--system") {
      usage("--system: bimanual_fw takes the system configuration its scenario names");
    } else {
      if (!parseDdsOption(argc, argv, i, o.dds_options)) usage("unknown option '" + a + "'");
      o.dds = true;
    }
  }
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
