// bimanual_can_emulator: the device side of the CAN FD protocol on a SocketCAN interface, for HIL.
// Single-device mode: it answers every valid command with the state of a trivial plant (the
// double-integrator arm or point-mass haptic device of hal/can/device, device.hpp), through a
// gremlin that injects faults on demand.
// ODE plant mode (--plant ode): the far side of `bimanual_fw --backend can`: one ODE world built
// from the scenario as the sim backend builds it serves both arms and both haptic devices, stepped
// in lockstep with the host's commands (can_ode_plant.hpp); no fault injection in this mode.
//
// The flags and their ranges: kUsage (--help). START/LEN/CYCLE count device cycles (answered
// commands, from 0); LEN "inf" = forever. On exit (SIGINT/SIGTERM, --duration, or --idle-exit
// seconds without a command after the first) it prints one summary line of key=value counters.
#include <poll.h>
#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bimanual/firmware/cli/args.hpp"
#include "bimanual/firmware/cli/values.hpp"
#include "bimanual/hal/can/device/device.hpp"
#include "bimanual/hal/can/device/gremlin.hpp"
#include "bimanual/hal/can/transport/socketcan_transport.hpp"
#include "bimanual/hal/clock.hpp"
#include "can_ode_plant.hpp"

namespace can = bimanual::hal::can;

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

double nowS() { return 1e-9 * static_cast<double>(bimanual::hal::monotonicNs()); }

constexpr const char* kUsage =
    "usage: bimanual_can_emulator --plant ode --scenario FILE [--interfaces LA,RA,LH,RH]\n"
    "           [--seed N] [--summary OUT.json] [--duration S] [--idle-exit S]\n"
    "           [--ready-file PATH] [--rt-priority P]\n"
    "       bimanual_can_emulator [--interface vcan0] [--device arm|haptic] [--node N]\n"
    "           [--duration S] [--idle-exit S] [--ready-file PATH] [--seed N] [--rt-priority P]\n"
    "           [--drop-pct P] [--drop-burst START:LEN] [--delay START:LEN[:CYCLES]]\n"
    "           [--duplicate START:LEN] [--reorder START:LEN] [--corrupt START:LEN[:EVERY]]\n"
    "           [--babble START:LEN[:FRAMES[:ID]]] [--silent-from CYCLE] [--bus-off-at CYCLE]\n"
    "  --plant ode: the scenario's ODE world behind all four devices (default interfaces\n"
    "  can0,can1,can2,can3; one name = all four on it); no fault injection in this mode\n"
    "  --interface: 1 to 15 characters; --node N: 0..15 (default 1)\n"
    "  --seed N: 0..2^53 (default: the scenario's; the gremlin's 1)\n"
    "  --duration S, --idle-exit S: 0 < S <= 86400 (default: until SIGINT or SIGTERM;\n"
    "  --idle-exit counts from the last command, after the first)\n"
    "  --rt-priority P: SCHED_FIFO 0..99 (default 0: none); --drop-pct P: 0..100 % of cycles\n"
    "  START, LEN, CYCLE count device cycles (answered commands, from 0), 0..1e12; LEN >= 1 or\n"
    "  inf = forever; CYCLES 1..1000 (default 2), EVERY 1..1000000 (default 1), FRAMES 1..1000\n"
    "  (default 50), ID 0..0x7FF (default 0x7FF)\n"
    "On exit it prints one summary line of key=value counters.\n";

[[noreturn]] void usage(const std::string& error) {
  if (error.empty()) {
    std::fputs(kUsage, stdout);
    std::exit(0);
  }
  std::fprintf(stderr, "bimanual_can_emulator: %s\n%s", error.c_str(), kUsage);
  std::exit(2);
}

constexpr long long kMaxCycle = 1000000000000LL;  // 31 years of 1 kHz cycles
constexpr double kMaxSeconds = 86400.0;

const char* const kFaultFlags[] = {"--drop-pct",  "--drop-burst",  "--delay",
                                   "--duplicate", "--reorder",     "--corrupt",
                                   "--babble",    "--silent-from", "--bus-off-at"};

const std::vector<bimanual::cli::Flag> kFlags = {
    {"--plant", true},     {"--scenario", true},   {"--interfaces", true},  {"--summary", true},
    {"--interface", true}, {"--device", true},     {"--node", true},        {"--duration", true},
    {"--idle-exit", true}, {"--ready-file", true}, {"--rt-priority", true}, {"--seed", true},
    {"--drop-pct", true},  {"--drop-burst", true}, {"--delay", true},       {"--duplicate", true},
    {"--reorder", true},   {"--corrupt", true},    {"--babble", true},      {"--silent-from", true},
    {"--bus-off-at", true}};

std::vector<std::string> split(const std::string& s, char separator) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  for (std::size_t c; (c = s.find(separator, pos)) != std::string::npos; pos = c + 1) {
    out.push_back(s.substr(pos, c - pos));
  }
  out.push_back(s.substr(pos));
  return out;
}

struct Window {
  can::FaultWindow window;
  std::vector<std::string> extra;  // the fields after START:LEN
};

// `shape` ("START:LEN[:CYCLES]") with at most `max_extra` fields after LEN. Throws
// std::invalid_argument naming the flag.
Window faultWindow(const std::string& flag, const std::string& text, const char* shape,
                   std::size_t max_extra) {
  std::vector<std::string> f = split(text, ':');
  if (f.size() < 2 || f.size() > 2 + max_extra) {
    throw std::invalid_argument(flag + ": '" + text + "' is not " + shape);
  }
  Window w;
  w.window.start = static_cast<std::uint64_t>(bimanual::cli::integer(flag, f[0], 0, kMaxCycle));
  w.window.length =
      f[1] == "inf" ? can::FaultWindow::kForever
                    : static_cast<std::uint64_t>(bimanual::cli::integer(flag, f[1], 1, kMaxCycle));
  w.extra.assign(f.begin() + 2, f.end());
  return w;
}

std::uint32_t field(const std::string& flag, const std::string& text, long long lo, long long hi) {
  return static_cast<std::uint32_t>(bimanual::cli::integer(flag, text, lo, hi));
}

void readWindows(const bimanual::cli::Args& args, can::GremlinConfig& g) {
  auto window = [&](const char* flag, const char* shape, std::size_t extra) {
    return faultWindow(flag, args.value(flag), shape, extra);
  };
  if (args.has("--drop-burst")) g.drop_burst = window("--drop-burst", "START:LEN", 0).window;
  if (args.has("--duplicate")) g.duplicate = window("--duplicate", "START:LEN", 0).window;
  if (args.has("--reorder")) g.reorder = window("--reorder", "START:LEN", 0).window;
  if (args.has("--delay")) {
    const Window w = window("--delay", "START:LEN[:CYCLES]", 1);
    g.delay = w.window;
    if (!w.extra.empty()) g.delay_cycles = field("--delay", w.extra[0], 1, 1000);
  }
  if (args.has("--corrupt")) {
    const Window w = window("--corrupt", "START:LEN[:EVERY]", 1);
    g.corrupt = w.window;
    if (!w.extra.empty()) g.corrupt_every = field("--corrupt", w.extra[0], 1, 1000000);
  }
  if (args.has("--babble")) {
    const Window w = window("--babble", "START:LEN[:FRAMES[:ID]]", 2);
    g.babble = w.window;
    if (w.extra.size() > 0) g.babble_frames_per_cycle = field("--babble", w.extra[0], 1, 1000);
    if (w.extra.size() > 1) {
      g.babble_id =
          static_cast<std::uint32_t>(bimanual::cli::integerOrHex("--babble", w.extra[1], 0, 0x7FF));
    }
  }
}

void readFaults(const bimanual::cli::Args& args, can::GremlinConfig& g) {
  if (args.has("--drop-pct")) {
    g.drop_probability =
        bimanual::cli::numberIn("--drop-pct", args.value("--drop-pct"), 0.0, 100.0) / 100.0;
  }
  readWindows(args, g);
  for (const char* flag : {"--silent-from", "--bus-off-at"}) {
    if (!args.has(flag)) continue;
    const auto cycle =
        static_cast<std::uint64_t>(bimanual::cli::integer(flag, args.value(flag), 0, kMaxCycle));
    (std::string(flag) == "--silent-from" ? g.silent_from : g.bus_off_at) = cycle;
  }
}

struct Options {
  std::string ifname = "vcan0", device = "arm", ready_file;
  int node = 1;
  int rt_priority = 0;
  double duration = 0.0, idle_exit = 0.0;  // 0: not given
  can::GremlinConfig g;
  bool faults = false;
  std::string plant, scenario, summary;
  std::vector<std::string> interfaces;  // --interfaces: 1 or 4 names
  long long seed = -1;                  // not given
};

void readCommon(const bimanual::cli::Args& args, Options& o) {
  namespace cli = bimanual::cli;
  if (args.has("--duration")) {
    o.duration = cli::duration("--duration", args.value("--duration"), kMaxSeconds);
  }
  if (args.has("--idle-exit")) {
    o.idle_exit = cli::duration("--idle-exit", args.value("--idle-exit"), kMaxSeconds);
  }
  if (args.has("--rt-priority")) {
    o.rt_priority =
        static_cast<int>(cli::integer("--rt-priority", args.value("--rt-priority"), 0, 99));
  }
  if (args.has("--seed")) {
    o.seed = cli::integer("--seed", args.value("--seed"), 0, 1LL << 53);
    o.g.seed = static_cast<std::uint64_t>(o.seed);
  }
  if (args.has("--node")) {
    o.node = static_cast<int>(cli::integer("--node", args.value("--node"), 0, can::kMaxNodeId));
  }
  o.ready_file = args.value("--ready-file");
  o.ifname = args.value("--interface", o.ifname);
  if (o.ifname.empty() || o.ifname.size() >= sizeof(can::SocketCanConfig{}.interface)) {
    throw std::invalid_argument("--interface: '" + o.ifname + "' is not 1 to 15 characters");
  }
  o.device = args.value("--device", o.device);
  if (o.device != "arm" && o.device != "haptic") {
    throw std::invalid_argument("--device: '" + o.device + "' is neither arm nor haptic");
  }
}

// The modes' combinations: --plant ode takes its own flags and no fault injection.
void checkMode(const Options& o) {
  if (o.plant.empty()) {
    if (!o.scenario.empty() || !o.interfaces.empty() || !o.summary.empty()) {
      throw std::invalid_argument("--scenario, --interfaces and --summary belong to --plant ode");
    }
    return;
  }
  if (o.plant != "ode") throw std::invalid_argument("--plant: '" + o.plant + "' is not ode");
  if (o.scenario.empty()) throw std::invalid_argument("--plant ode needs --scenario FILE");
  if (o.faults) {
    throw std::invalid_argument(
        "fault injection is not available with --plant ode (single-device mode)");
  }
}

// Throws std::invalid_argument naming the flag; exits 0 after --help.
Options parseOptions(int argc, char** argv) {
  const bimanual::cli::Args args(argc, argv, kFlags);
  if (args.help()) usage("");
  Options o;
  o.plant = args.value("--plant");
  o.scenario = args.value("--scenario");
  if (args.has("--interfaces")) {
    o.interfaces = split(args.value("--interfaces"), ',');
    if (o.interfaces.size() != 1 && o.interfaces.size() != 4) {
      throw std::invalid_argument("--interfaces needs 1 or 4 comma-separated names");
    }
  }
  o.summary = args.value("--summary");
  readCommon(args, o);
  readFaults(args, o.g);
  for (const char* flag : kFaultFlags) o.faults = o.faults || args.has(flag);
  checkMode(o);
  return o;
}

int runPlant(const Options& opt) {
  bimanual::host::OdePlantOptions o;
  o.scenario = opt.scenario;
  o.seed = opt.seed;
  o.duration = opt.duration;
  o.idle_exit = opt.idle_exit;
  o.ready_file = opt.ready_file;
  o.summary = opt.summary;
  o.rt_priority = opt.rt_priority;
  const std::vector<std::string>& names = opt.interfaces;
  if (!names.empty()) {
    for (std::size_t k = 0; k < 4; ++k) o.interfaces[k] = names[names.size() == 1 ? 0 : k];
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try {
    return bimanual::host::runOdePlant(o, g_stop);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bimanual_can_emulator: error: %s\n", e.what());
    return 1;
  }
}

// Single-device mode: one device behind the gremlin until a signal, --duration or --idle-exit.
int runDevice(const Options& o) {
  const std::string& ifname = o.ifname;
  const std::string& device = o.device;
  const int node = o.node;
  const int rt_priority = o.rt_priority;
  can::GremlinConfig g = o.g;
  const auto n8 = static_cast<std::uint8_t>(node);
  const bool arm = device == "arm";
  g.cycle_id = arm ? can::armStateKinematicsId(n8) : can::hapticStateId(n8);

  can::SocketCanConfig sc;
  std::snprintf(sc.interface, sizeof sc.interface, "%s", ifname.c_str());
  sc.filter_ids[0] = arm ? can::armCommandId(n8) : can::hapticCommandId(n8);
  sc.filter_count = 1;
  sc.receive_errors = false;
  can::SocketCanTransport transport;
  if (auto s = transport.open(sc); !s.ok()) {
    std::fprintf(stderr, "bimanual_can_emulator: %s on %s (%s)\n", s.reason(), ifname.c_str(),
                 std::strerror(transport.lastErrno()));
    return 1;
  }
  can::Gremlin gremlin(transport, g);
  can::DoubleIntegratorArm arm_plant;
  can::PointMassHaptic haptic_plant;
  can::ArmDevice arm_dev(gremlin, arm_plant, n8);
  can::HapticDevice haptic_dev(gremlin, haptic_plant, n8);

  // A device answers within microseconds; on a shared CPU (the HIL guest) only a real-time
  // priority above the controller's gives the emulator that property.
  if (rt_priority > 0) {
    sched_param sp{};
    sp.sched_priority = rt_priority;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0 || mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
      std::fprintf(stderr,
                   "bimanual_can_emulator: warning: SCHED_FIFO %d / mlockall not permitted\n",
                   rt_priority);
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  if (!o.ready_file.empty()) std::ofstream(o.ready_file) << "ready\n";
  const double t0 = nowS();
  double last_cmd = 0.0;
  bool any = false;
  while (!g_stop) {
    const double t = nowS();
    if (o.duration > 0.0 && t - t0 >= o.duration) break;
    if (o.idle_exit > 0.0 && any && t - last_cmd >= o.idle_exit) break;
    if (!transport.waitReadable(20)) continue;
    const int served = arm ? arm_dev.poll() : haptic_dev.poll();
    if (served > 0) {
      any = true;
      last_cmd = nowS();
    }
  }
  const can::DeviceCounters& c = arm ? arm_dev.counters() : haptic_dev.counters();
  const can::GremlinCounters& gc = gremlin.gremlinCounters();
  std::printf(
      "emulator device=%s node=%d commands_accepted=%llu commands_rejected=%llu "
      "commands_out_of_order=%llu commands_lost=%llu states_sent=%llu tx_failures=%llu "
      "gremlin_cycles=%llu dropped=%llu delayed=%llu duplicated=%llu reordered=%llu "
      "corrupted=%llu babbled=%llu silenced=%llu bus_off_sent=%llu\n",
      device.c_str(), node, static_cast<unsigned long long>(c.commands_accepted),
      static_cast<unsigned long long>(c.commands_rejected),
      static_cast<unsigned long long>(c.commands_out_of_order),
      static_cast<unsigned long long>(c.commands_lost),
      static_cast<unsigned long long>(c.states_sent),
      static_cast<unsigned long long>(c.tx_failures), static_cast<unsigned long long>(gc.cycles),
      static_cast<unsigned long long>(gc.dropped), static_cast<unsigned long long>(gc.delayed),
      static_cast<unsigned long long>(gc.duplicated), static_cast<unsigned long long>(gc.reordered),
      static_cast<unsigned long long>(gc.corrupted), static_cast<unsigned long long>(gc.babbled),
      static_cast<unsigned long long>(gc.silenced),
      static_cast<unsigned long long>(gc.bus_off_sent));
  std::fflush(stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  try {
    o = parseOptions(argc, argv);
  } catch (const std::invalid_argument& e) {
    usage(e.what());
  }
  return o.plant.empty() ? runDevice(o) : runPlant(o);
}
