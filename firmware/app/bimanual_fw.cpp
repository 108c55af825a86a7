// bimanual_fw: the controller's main program.
//
//   bimanual_fw --backend sim --scenario FILE [--fast] [--no-seiko] [--summary OUT.json]
//               [--csv DIR] [--seed N] [--duration S] [--dds] [--domain N] [--dds-config FILE]
//   bimanual_fw --backend can --scenario FILE [--interfaces A,B,C,D] [same options, no --fast]
//
// --backend sim steps an ODE world in lockstep after each cycle; --backend can drives the arms
// and haptic devices over CAN FD (hal/can, docs/can_protocol.md) in real time, against the clock;
// the devices (or bimanual_can_emulator --plant ode) answer on the far side of the bus.
//
// Init phase: configuration, URDF, every object and buffer. Real-time phase: the loop, which
// neither allocates, locks, throws nor does I/O (counted by the allocation probe on this thread).
// Shutdown: summary, CSV.
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include "bimanual/control/math/lie.hpp"
#include "bimanual/firmware/alloc_probe/alloc_probe.hpp"
#include "bimanual/firmware/run/can_backend.hpp"
#include "bimanual/firmware/telemetry/commands_subscriber.hpp"
#include "bimanual/firmware/loop/control_loop.hpp"
#include "bimanual/firmware/report/csv_log.hpp"
#include "bimanual/firmware/rt/periodic_clock.hpp"
#include "bimanual/firmware/rt/rt_setup.hpp"
#include "bimanual/firmware/report/run_summary.hpp"
#include "bimanual/firmware/config/scenario.hpp"
#include "bimanual/firmware/run/sim_backend.hpp"
#include "bimanual/firmware/telemetry/telemetry_publisher.hpp"

namespace bf = bimanual::firmware;
using bimanual::SE3;
using bimanual::Vector3;

namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

struct Options {
  std::string backend = "sim";
  std::string scenario;
  bool fast = false;
  bool no_seiko = false;
  std::string summary;
  std::string csv_dir;
  long long seed = -1;
  double duration = -1.0;
  bool dds = false;
  bf::DdsOptions dds_options;
  std::string interfaces = "can0,can1,can2,can3";
  long overrun_cycles = -1;  // -1: the system configuration's safety.overrun_cycles
};

[[noreturn]] void usage(const std::string& error) {
  const bool help = error == "help";
  std::fprintf(help ? stdout : stderr,
               "%s%s"
               "usage: bimanual_fw --backend sim|can --scenario FILE [--fast] [--no-seiko]\n"
               "                   [--summary OUT.json] [--csv DIR] [--seed N] [--duration S]\n"
               "                   [--dds] [--domain N] [--dds-config FILE]\n"
               "                   [--interfaces LEFT_ARM,RIGHT_ARM,LEFT_HAPTIC,RIGHT_HAPTIC]\n"
               "                   [--overrun-cycles N]\n"
               "  --backend can: CAN FD devices on SocketCAN (default can0,can1,can2,can3; one\n"
               "  name = all four on it), real time only (no --fast)\n"
               "  --overrun-cycles N: consecutive missed deadlines before the fault (default: the\n"
               "  system configuration's safety.overrun_cycles; for a guest whose timer is late)\n",
               help ? "" : "bimanual_fw: ", help ? "" : (error + "\n").c_str());
  std::exit(help ? 0 : 2);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(a + " needs a value");
      return argv[++i];
    };
    try {
      if (a == "--backend")
        o.backend = value();
      else if (a == "--scenario")
        o.scenario = value();
      else if (a == "--fast")
        o.fast = true;
      else if (a == "--no-seiko")
        o.no_seiko = true;
      else if (a == "--summary")
        o.summary = value();
      else if (a == "--csv")
        o.csv_dir = value();
      else if (a == "--seed")
        o.seed = std::stoll(value());
      else if (a == "--duration")
        o.duration = std::stod(value());
      else if (a == "--dds")
        o.dds = true;
      else if (a == "--interfaces")
        o.interfaces = value();
      else if (a == "--overrun-cycles")
        o.overrun_cycles = std::stol(value());
      else if (bf::parseDdsOption(argc, argv, i, o.dds_options))
        o.dds = true;
      else if (a == "--help" || a == "-h")
        usage("help");
      else
        usage("unknown option '" + a + "'");
    } catch (const std::invalid_argument&) {
      usage("bad value for " + a);
    } catch (const std::out_of_range&) {
      usage("value out of range for " + a);
    }
  }
  if (o.backend != "sim" && o.backend != "can")
    usage("backend '" + o.backend + "' is not available in this build (sim, can)");
  if (o.scenario.empty()) usage("--scenario FILE is required with --backend " + o.backend);
  if (o.backend == "can" && o.fast)
    usage("--fast needs a plant stepped in lockstep (--backend sim); CAN devices run in real time");
  if (o.seed < -1 || (o.duration != -1.0 && !(o.duration > 0.0))) usage("bad --seed or --duration");
  if (o.overrun_cycles != -1 && (o.overrun_cycles < 1 || o.overrun_cycles > 1000000))
    usage("--overrun-cycles must be 1..1000000");
  return o;
}

std::array<double, 3> arr(const Vector3& v) { return {v.x(), v.y(), v.z()}; }
std::array<double, 3> rpy(const bimanual::Matrix3& R) {
  const Vector3 e = R.eulerAngles(2, 1, 0);  // yaw, pitch, roll
  return {e(2), e(1), e(0)};
}

// Pushes the scenario's timed commands into the loop's command ring as time passes: the scripted
// operator station. Runs on the loop thread (the ring is its source), so it must not allocate.
class ScriptedStation {
 public:
  explicit ScriptedStation(const bf::Scenario& s) : commands_(s.commands), ring_(64) {}
  bf::CommandRing& ring() { return ring_; }
  void advance(double t) noexcept {
    while (next_ < commands_.size() && commands_[next_].t <= t + 1e-9) {
      (void)ring_.tryPush(commands_[next_].command);
      ++next_;
    }
  }

 private:
  std::vector<bf::TimedCommand> commands_;
  std::size_t next_ = 0;
  bf::CommandRing ring_;
};

// The commanded and adapted object motion since the switch to bimanual mode, and the first cycle
// a shoulder delivers its configured limit: how far the object followed the operator before the
// limit bound, and how far SEIKO's adapted pose fell behind the command before and after.
struct MotionWatch {
  static constexpr int kShoulder = 1;
  static constexpr double kBindRatio = 0.99;
  bool started = false;
  SE3 X_W_O_start;    // commanded object pose at the switch
  SE3 X_W_box_start;  // simulated object at the start of the run
  double bind_time = -1.0;
  Vector3 target_at_bind = Vector3::Zero(), adapted_at_bind = Vector3::Zero();
  double max_angle_before_bind = 0.0, max_angle = 0.0, max_distance = 0.0;
  Vector3 max_offset = Vector3::Zero();

  void begin(const bimanual::sim::SimWorld& world) { X_W_box_start = world.boxPose(); }
  Vector3 rotationSinceSwitch(const SE3& X) const {
    return bimanual::lie::so3Log(X.R * X_W_O_start.R.transpose());
  }
  void observe(double t, const bf::ControlLoop& loop, const bimanual::pipeline::BimanualController& controller) {
    if (loop.stateMachine().mode() != bimanual::Mode::kBimanual) return;
    const bimanual::pipeline::ControllerOutputs& out = loop.outputs();
    if (!started) {
      started = true;
      X_W_O_start = out.X_W_O_commanded;
    }
    const double angle =
        bimanual::lie::so3Angle(out.X_W_O_commanded.R.transpose() * out.X_W_O_adapted.R);
    max_angle = std::max(max_angle, angle);
    const Vector3 offset = out.X_W_O_adapted.p - out.X_W_O_commanded.p;
    max_distance = std::max(max_distance, offset.norm());
    max_offset = max_offset.cwiseMax(offset.cwiseAbs());
    if (bind_time >= 0.0) return;
    max_angle_before_bind = std::max(max_angle_before_bind, angle);
    const auto& ratio = controller.seikoSolver().config().torque_limit_ratio;
    for (int a = 0; a < 2; ++a) {
      const double limit = ratio(7 * a + kShoulder) * loop.inputs().tau_max[a](kShoulder);
      if (std::abs(out.tau_total[a](kShoulder)) >= kBindRatio * limit) {
        bind_time = t;
        target_at_bind = rotationSinceSwitch(out.X_W_O_commanded);
        adapted_at_bind = rotationSinceSwitch(out.X_W_O_adapted);
      }
    }
  }
};

// BIMANUAL_TRACE=N prints the simulation's truth every N cycles (debugging aid; it does I/O on the
// loop thread, so it is off by default, never for a real-time run, and stdio's first use may show
// up in allocations_after_init).
void traceLine(double t, const bf::SimBackend& b, const bf::ControlLoop& loop) {
  const Vector3 p = b.objectPosition();
  const bimanual::Vector6& wl = b.world->padContactWrench(0);
  const bimanual::Vector6& wr = b.world->padContactWrench(1);
  const auto& out = loop.outputs();
  const SE3 XL = b.world->padContactPose(0), XR = b.world->padContactPose(1);
  const bimanual::Matrix3 Rb = b.world->boxPose().R;
  const Vector3 eb = Rb.eulerAngles(2, 1, 0);
  const Vector3 eL = (Rb.transpose() * XL.R).eulerAngles(2, 1, 0);
  std::fprintf(stderr,
               "t=%.3f box (%.4f %.4f %.4f) padL (%.4f %.4f %.4f) padR (%.4f %.4f %.4f) "
               "FL (%.1f %.1f %.1f) FR (%.1f %.1f %.1f) nL %d nR %d adapted (%.4f %.4f %.4f)\n",
               t, p.x(), p.y(), p.z(), XL.p.x(), XL.p.y(), XL.p.z(), XR.p.x(), XR.p.y(), XR.p.z(),
               wl(3), wl(4), wl(5), wr(3), wr(4), wr(5), b.world->padContactCount(0),
               b.world->padContactCount(1), out.X_W_O_adapted.p.x(), out.X_W_O_adapted.p.y(),
               out.X_W_O_adapted.p.z());
  std::fprintf(stderr, "  box ypr (%.3f %.3f %.3f), pad L in box ypr (%.3f %.3f %.3f)\n", eb(0),
               eb(1), eb(2), eL(0), eL(1), eL(2));
  for (int i = 0; i < b.world->extraBoxCount(); ++i) {
    const SE3 X = b.world->extraBoxPose(i);
    const Vector3 e = X.R.eulerAngles(2, 1, 0);
    std::fprintf(stderr, "  stacked box %d (%.4f %.4f %.4f) ypr (%.3f %.3f %.3f)\n", i, X.p.x(),
                 X.p.y(), X.p.z(), e(0), e(1), e(2));
  }
}

int run(const Options& opt) {
  const char* trace_env = std::getenv("BIMANUAL_TRACE");
  const long trace = trace_env != nullptr ? std::atol(trace_env) : 0;
  bf::Scenario scenario = bf::loadScenario(opt.scenario);
  if (opt.seed >= 0) scenario.seed = static_cast<std::uint64_t>(opt.seed);
  if (opt.duration > 0.0) scenario.duration = opt.duration;
  if (opt.overrun_cycles > 0)
    scenario.system.safety.overrun_cycles = static_cast<int>(opt.overrun_cycles);
  const auto& robot = scenario.system.robot;
  const auto left = bf::loadArmModel(robot, robot.X_W_base_left);
  const auto right = bf::loadArmModel(robot, robot.X_W_base_right);

  // Exactly one of the two backends; the loop and the controller are the same for both.
  std::unique_ptr<bf::SimBackend> sim;
  std::unique_ptr<bf::CanBackend> can;
  bf::LoopDevices devices;
  if (opt.backend == "sim") {
    sim = std::make_unique<bf::SimBackend>(bf::makeSimBackend(scenario, left, right));
    devices = sim->devices();
  } else {
    bf::CanBackendOptions can_options;
    can_options.interfaces = bf::parseCanInterfaces(opt.interfaces);
    can = bf::makeCanBackend(can_options);
    devices = can->devices();
  }
  bimanual::pipeline::ControllerConfig controller_config = bf::controllerConfigFor(scenario, !opt.no_seiko);
  controller_config.backend_compensates_gravity = devices.arms[0]->compensatesGravity();
  if (devices.arms[1]->compensatesGravity() != controller_config.backend_compensates_gravity) {
    throw std::runtime_error("both arm backends must agree on gravity compensation");
  }
  bimanual::pipeline::BimanualController controller(left, right, controller_config, robot.hand_frame.c_str());
  bf::ControlLoop loop(devices, controller, scenario.system.safety, scenario.system.loop.period);
  ScriptedStation station(scenario);
  loop.addCommandSource(&station.ring());

  std::unique_ptr<bf::DdsParticipant> participant;
  std::unique_ptr<bf::TelemetryPublisher> publisher;
  std::unique_ptr<bf::CommandSubscriber> subscriber;
  if (opt.dds) {
    bf::DdsOptions dds = opt.dds_options;
    if (dds.config.empty() && std::getenv("CYCLONEDDS_URI") == nullptr) {
      dds.config = scenario.system.dds_config_path;
    }
    participant = std::make_unique<bf::DdsParticipant>(dds);
    publisher = std::make_unique<bf::TelemetryPublisher>(*participant, bf::TelemetryConfig{});
    subscriber =
        std::make_unique<bf::CommandSubscriber>(*participant, bf::CommandSubscriberConfig{});
    publisher->start();
    subscriber->start();
    loop.setTelemetry(&publisher->rings());
    std::fprintf(stderr, "bimanual_fw: DDS domain %u (%s)\n", participant->domainId(),
                 participant->configSource().c_str());
  }
  const std::uint64_t cycles =
      static_cast<std::uint64_t>(std::llround(scenario.duration / scenario.system.loop.period));
  bf::CsvLog csv(opt.csv_dir.empty() ? 0 : cycles, 10);

  loop.boot();

  bf::RunSummary summary;
  bf::RtSetupReport rt;
  if (!opt.fast) {
    bf::RtSettings settings;
    settings.lock_memory = scenario.system.loop.lock_memory;
    settings.fifo_priority = scenario.system.loop.fifo_priority;
    settings.cpu = scenario.system.loop.cpu;
    rt = bf::setupRealtime(settings);
    for (const auto& w : rt.warnings) {
      std::fprintf(stderr, "bimanual_fw: warning: %s\n", w.c_str());
      summary.warnings.push_back(w);
    }
  }
  bf::ObjectWatch watch;
  watch.mu = scenario.object.mu;
  if (sim) watch.begin(*sim->world);
  MotionWatch motion;
  if (sim) motion.begin(*sim->world);
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);

  // ---- real-time phase ----
  bf::PeriodicClock clock(std::llround(scenario.system.loop.period * 1e9), opt.fast);
  bimanual::rt::armAllocationCounter();
  clock.start();
  std::uint64_t done = 0;
  bool overrun = false;
  for (; done < cycles && g_stop == 0; ++done) {
    const double t = static_cast<double>(done) * scenario.system.loop.period;
    station.advance(t);
    if (subscriber) {
      bf::Command c;
      while (subscriber->popAccepted(c)) (void)station.ring().tryPush(c);
    }
    loop.cycle(t, overrun);
    if (can) can->endCycle();
    if (sim) {
      bimanual::rt::pauseAllocationCounter();  // the physical world, not the controller
      sim->world->step();
      bimanual::rt::resumeAllocationCounter();
      watch.observe(*sim->world, loop.stateMachine().mode() == bimanual::Mode::kBimanual);
      if (trace > 0 && done % static_cast<std::uint64_t>(trace) == 0) traceLine(t, *sim, loop);
    }
    motion.observe(t, loop, controller);
    csv.record(loop, std::llround(t * 1e9));
    overrun = clock.waitNext() > 0;
  }
  summary.allocations_after_init = bimanual::rt::disarmAllocationCounter();
  // ---- shutdown ----
  if (subscriber) subscriber->stop();
  if (publisher) publisher->stop();

  const bf::LoopStatistics& st = loop.statistics();
  const bimanual::pipeline::ControllerOutputs& out = loop.outputs();
  summary.scenario = scenario.name;
  summary.backend = opt.backend;
  summary.seiko_enabled = !opt.no_seiko;
  summary.seed = scenario.seed;
  summary.cycles = st.cycles;
  summary.duration_s = static_cast<double>(st.cycles) * scenario.system.loop.period;
  summary.object_observed = sim != nullptr;
  summary.object_dropped = watch.dropped;
  for (int j = 0; j < 14; ++j) {
    summary.torque_limit_ratio[static_cast<std::size_t>(j)] =
        controller.seikoSolver().config().torque_limit_ratio(j);
  }
  summary.max_torque_ratio = st.max_torque_ratio;
  summary.max_shoulder_torque_ratio = st.max_shoulder_torque_ratio;
  summary.max_friction_ratio = watch.max_friction_ratio;
  summary.max_equilibrium_residual = st.max_equilibrium_residual;
  summary.initial_object_position = arr(watch.start);
  if (sim) summary.final_object_position = arr(sim->objectPosition());
  summary.final_object_target_position = arr(out.X_W_O_commanded.p);
  summary.final_object_adapted_position = arr(out.X_W_O_adapted.p);
  if (sim) summary.final_object_rpy = rpy(sim->world->boxPose().R);
  summary.final_object_target_rpy = rpy(out.X_W_O_commanded.R);
  summary.final_object_adapted_rpy = rpy(out.X_W_O_adapted.R);
  summary.max_object_slip = watch.max_slip;
  summary.max_pad_normal_force = watch.max_normal_force;
  summary.pad_normal_force_limit = scenario.system.seiko.object.contact.f_max;
  if (sim && scenario.goal.enabled) {
    summary.goal_enabled = true;
    summary.goal_position = arr(scenario.goal.position);
    summary.goal_tolerance = scenario.goal.tolerance;
    const Vector3 error = sim->world->boxPose().p - scenario.goal.position;
    summary.final_goal_offset = arr(error);
    summary.final_goal_error = error.norm();
  }
  if (sim) {
    summary.final_object_rotation =
        arr(bimanual::lie::so3Log(sim->world->boxPose().R * motion.X_W_box_start.R.transpose()));
  }
  if (motion.started) {
    summary.final_object_target_rotation = arr(motion.rotationSinceSwitch(out.X_W_O_commanded));
    summary.final_object_adapted_rotation = arr(motion.rotationSinceSwitch(out.X_W_O_adapted));
  }
  summary.shoulder_bind_time_s = motion.bind_time;
  summary.target_rotation_at_bind = arr(motion.target_at_bind);
  summary.adapted_rotation_at_bind = arr(motion.adapted_at_bind);
  summary.max_adaptation_angle_before_bind = motion.max_angle_before_bind;
  summary.max_adaptation_angle = motion.max_angle;
  summary.max_adaptation_distance = motion.max_distance;
  summary.max_adaptation_offset = arr(motion.max_offset);
  summary.overruns = clock.overruns();
  summary.torque_clamps = out.torque_clamps;
  summary.rate_clamps = out.rate_clamps;
  summary.seiko_failures = st.seiko_failures;
  summary.cycle_time_us = {st.cycle_us.quantile(0.5), st.cycle_us.quantile(0.99),
                           st.cycle_us.max()};
  summary.seiko_time_us = {st.seiko_us.quantile(0.5), st.seiko_us.quantile(0.99),
                           st.seiko_us.max()};
  summary.final_mode = bimanual::modeName(loop.stateMachine().mode());
  const bf::StateMachine& sm = loop.stateMachine();
  for (std::uint64_t i = sm.firstEvent(); i < sm.eventCount(); ++i) {
    const bf::Event& e = sm.event(i);
    char line[160];
    std::snprintf(line, sizeof line, "t=%.3f %s->%s%s%s%s", static_cast<double>(e.cycle) * 1e-3,
                  bimanual::modeName(e.from), bimanual::modeName(e.to),
                  e.request != bf::Request::kNone ? " request=" : "",
                  e.request != bf::Request::kNone ? bf::toString(e.request) : "",
                  e.accepted ? "" : " (refused)");
    summary.events.emplace_back(line);
    if (e.fault != bf::FaultCode::kNone) {
      summary.faults.emplace_back(std::string(bf::toString(e.fault)) + " (detail " +
                                  std::to_string(e.fault_detail) + ")");
    }
  }
  if (can) {
    for (const bf::CanDeviceReport& r : can->reports()) {
      bf::CanLinkSummary c;
      c.device = r.name;
      c.interface = r.interface;
      c.node = r.node;
      c.commands_sent = r.link.commands_sent;
      c.states_received = r.link.states_completed;
      c.frames_accepted = r.link.frames_accepted;
      c.lost = r.link.lost_frames;
      c.late = r.link.stale_reads;
      c.corrupt = r.link.rejectedCorrupt();
      c.duplicates = r.link.duplicates;
      c.out_of_order = r.link.out_of_order;
      c.error_frames = r.link.error_frames;
      c.bus_off = r.link.bus_off;
      c.faults_latched = r.link.faults_latched;
      c.tx_failures = r.link.tx_failures;
      c.fault_reason = r.fault_reason;
      summary.can_links.push_back(c);
    }
  }
  if (!opt.summary.empty()) bf::writeJson(summary, opt.summary);
  if (!opt.csv_dir.empty()) csv.write(opt.csv_dir);
  bf::printHumanSummary(summary, stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Options options = parse(argc, argv);
  try {
    return run(options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bimanual_fw: error: %s\n", e.what());
    return 1;
  }
}
