// bimanual_can_emulator: the device side of the CAN FD protocol on a SocketCAN interface, for HIL.
// Single-device mode: it answers every valid command with the state of a trivial plant (the
// double-integrator arm or point-mass haptic device of hal/can/device, device.hpp), through a
// gremlin that injects faults on demand.
// ODE plant mode (--plant ode): the far side of `bimanual_fw --backend can`: one ODE world built
// from the scenario as the sim backend builds it serves both arms and both haptic devices, stepped
// in lockstep with the host's commands (can_ode_plant.hpp); no fault injection in this mode.
//
//   bimanual_can_emulator --plant ode --scenario FILE [--interfaces LA,RA,LH,RH] [--seed N]
//       [--summary OUT.json] [--duration S] [--idle-exit S] [--ready-file PATH] [--rt-priority P]
//
//   bimanual_can_emulator [--interface vcan0] [--device arm|haptic] [--node N] [--duration S]
//       [--idle-exit S] [--ready-file PATH] [--seed N] [--rt-priority P]
//       [--drop-pct P] [--drop-burst START:LEN] [--delay START:LEN[:CYCLES]]
//       [--duplicate START:LEN] [--reorder START:LEN] [--corrupt START:LEN[:EVERY]]
//       [--babble START:LEN[:FRAMES[:ID]]] [--silent-from CYCLE] [--bus-off-at CYCLE]
//
// START/LEN/CYCLE count device cycles (answered commands, from 0); LEN "inf" = forever.
// On exit (SIGINT/SIGTERM, --duration, or --idle-exit seconds without a command after the first)
// it prints one summary line of key=value counters.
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
#include <string>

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

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr, "bimanual_can_emulator: %s (see the header of bimanual_can_emulator.cpp)\n",
               why);
  std::exit(2);
}

std::uint64_t parseCount(const std::string& s, const char* opt) {
  if (s == "inf") return can::FaultWindow::kForever;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(s.c_str(), &end, 0);
  if (s.empty() || *end != '\0') usage((std::string("bad number '") + s + "' for " + opt).c_str());
  return v;
}

// "A:B[:C[:D]]" -> up to 4 fields.
int splitFields(const std::string& s, std::string out[4], char separator = ':') {
  int n = 0;
  std::size_t pos = 0;
  while (n < 4) {
    const std::size_t c = s.find(separator, pos);
    out[n++] = s.substr(pos, c == std::string::npos ? std::string::npos : c - pos);
    if (c == std::string::npos) break;
    pos = c + 1;
  }
  return n;
}

can::FaultWindow parseWindow(const std::string& s, const char* opt, std::string rest[4],
                             int* fields) {
  *fields = splitFields(s, rest);
  if (*fields < 2) usage((std::string(opt) + " needs START:LEN").c_str());
  return can::FaultWindow{parseCount(rest[0], opt), parseCount(rest[1], opt)};
}

}  // namespace

int main(int argc, char** argv) {
  std::string ifname = "vcan0", device = "arm", ready_file;
  int node = 1;
  int rt_priority = 0;
  double duration = 0.0, idle_exit = 0.0;
  can::GremlinConfig g;
  std::string plant, scenario, interfaces, summary;
  long long seed = -1;
  bool faults = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) usage((a + " needs a value").c_str());
      return argv[++i];
    };
    std::string f[4];
    int n = 0;
    const bool fault_option = a.rfind("--drop", 0) == 0 || a == "--delay" || a == "--duplicate" ||
                              a == "--reorder" || a == "--corrupt" || a == "--babble" ||
                              a == "--silent-from" || a == "--bus-off-at";
    faults = faults || fault_option;
    if (a == "--plant")
      plant = next();
    else if (a == "--scenario")
      scenario = next();
    else if (a == "--interfaces")
      interfaces = next();
    else if (a == "--summary")
      summary = next();
    else if (a == "--interface")
      ifname = next();
    else if (a == "--device")
      device = next();
    else if (a == "--node")
      node = static_cast<int>(parseCount(next(), "--node"));
    else if (a == "--duration")
      duration = std::atof(next().c_str());
    else if (a == "--idle-exit")
      idle_exit = std::atof(next().c_str());
    else if (a == "--ready-file")
      ready_file = next();
    else if (a == "--rt-priority")
      rt_priority = static_cast<int>(parseCount(next(), "--rt-priority"));
    else if (a == "--seed") {
      g.seed = parseCount(next(), "--seed");
      seed = static_cast<long long>(g.seed);
    } else if (a == "--drop-pct")
      g.drop_probability = std::atof(next().c_str()) / 100.0;
    else if (a == "--drop-burst")
      g.drop_burst = parseWindow(next(), "--drop-burst", f, &n);
    else if (a == "--delay") {
      g.delay = parseWindow(next(), "--delay", f, &n);
      if (n > 2) g.delay_cycles = static_cast<std::uint32_t>(parseCount(f[2], "--delay"));
    } else if (a == "--duplicate")
      g.duplicate = parseWindow(next(), "--duplicate", f, &n);
    else if (a == "--reorder")
      g.reorder = parseWindow(next(), "--reorder", f, &n);
    else if (a == "--corrupt") {
      g.corrupt = parseWindow(next(), "--corrupt", f, &n);
      if (n > 2) g.corrupt_every = static_cast<std::uint32_t>(parseCount(f[2], "--corrupt"));
    } else if (a == "--babble") {
      g.babble = parseWindow(next(), "--babble", f, &n);
      if (n > 2)
        g.babble_frames_per_cycle = static_cast<std::uint32_t>(parseCount(f[2], "--babble"));
      if (n > 3) g.babble_id = static_cast<std::uint32_t>(parseCount(f[3], "--babble"));
    } else if (a == "--silent-from")
      g.silent_from = parseCount(next(), "--silent-from");
    else if (a == "--bus-off-at")
      g.bus_off_at = parseCount(next(), "--bus-off-at");
    else if (a == "-h" || a == "--help")
      usage("help");
    else
      usage(("unknown option " + a).c_str());
  }
  if (!plant.empty()) {
    if (plant != "ode") usage("--plant must be ode");
    if (scenario.empty()) usage("--plant ode needs --scenario FILE");
    if (faults) usage("fault injection is not available with --plant ode (single-device mode)");
    bimanual::host::OdePlantOptions o;
    o.scenario = scenario;
    o.seed = seed;
    o.duration = duration;
    o.idle_exit = idle_exit;
    o.ready_file = ready_file;
    o.summary = summary;
    o.rt_priority = rt_priority;
    if (!interfaces.empty()) {
      std::string names[4];
      const int count = splitFields(interfaces, names, ',');
      if (count != 1 && count != 4) usage("--interfaces needs 1 or 4 comma-separated names");
      for (int k = 0; k < 4; ++k)
        o.interfaces[static_cast<std::size_t>(k)] = names[count == 1 ? 0 : k];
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
  if (!scenario.empty() || !interfaces.empty() || !summary.empty())
    usage("--scenario, --interfaces and --summary belong to --plant ode");
  if (node < 0 || node > can::kMaxNodeId) usage("--node must be 0..15");
  if (device != "arm" && device != "haptic") usage("--device must be arm or haptic");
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
  if (!ready_file.empty()) std::ofstream(ready_file) << "ready\n";
  const double t0 = nowS();
  double last_cmd = 0.0;
  bool any = false;
  while (!g_stop) {
    const double t = nowS();
    if (duration > 0.0 && t - t0 >= duration) break;
    if (idle_exit > 0.0 && any && t - last_cmd >= idle_exit) break;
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
