// bimanual_fw: the controller's main program (usage: options.cpp, or --help).
// Init phase: configuration, models, the backend, every object and buffer (firmware/run's Run).
// Real-time phase: Run::execute, whose cycles neither allocate, lock, throw nor do I/O (counted
// by the allocation probe on this thread). Shutdown: summary, CSV.
#include <array>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "bimanual/firmware/remote/remote_haptic.hpp"
#include "bimanual/firmware/report/summary.hpp"
#include "bimanual/firmware/rt/rt_setup.hpp"
#include "bimanual/firmware/run/run.hpp"
#include "bimanual/firmware/telemetry/commands_subscriber.hpp"
#include "bimanual/firmware/telemetry/remote_device_link.hpp"
#include "bimanual/firmware/telemetry/security_monitor.hpp"
#include "bimanual/firmware/telemetry/telemetry_publisher.hpp"
#include "options.hpp"

namespace bf = bimanual::firmware;

namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

// --haptic dds: the operator's two devices at the station, reached over DDS.
struct RemoteDevices {
  std::array<std::unique_ptr<bf::RemoteHaptic>, 2> devices;

  explicit RemoteDevices(const bf::RemoteHapticConfig& config) {
    for (int h = 0; h < 2; ++h) {
      auto& d = devices[static_cast<std::size_t>(h)];
      d = std::make_unique<bf::RemoteHaptic>(h, config);
      for (const bimanual::hal::Status& s : {d->open(), d->configure(), d->start()}) {
        if (!s.ok()) throw std::runtime_error(std::string(d->name()) + ": " + s.reason());
      }
    }
  }
  std::array<bf::RemoteHaptic*, 2> pointers() const { return {devices[0].get(), devices[1].get()}; }
};

// Telemetry out of the loop's rings and validated station commands into it, over DDS; the remote
// devices' states in and their feedback out.
struct Dds {
  std::unique_ptr<bf::DdsParticipant> participant;
  std::unique_ptr<bf::TelemetryPublisher> publisher;
  std::unique_ptr<bf::CommandSubscriber> subscriber;
  std::unique_ptr<bf::RemoteDeviceLink> remote;

  Dds(bf::DdsOptions options, const bf::SystemConfig& system, bf::Run& run,
      const RemoteDevices* devices) {
    if (options.config.empty() && std::getenv("CYCLONEDDS_URI") == nullptr) {
      options.config = system.dds_config_path;
    }
    if (options.security.directory.empty()) options.security.directory = system.security_directory;
    if (options.security.identity.empty()) options.security.identity = "controller";
    participant = std::make_unique<bf::DdsParticipant>(options);
    secured = options.security.enabled();
    publisher = std::make_unique<bf::TelemetryPublisher>(*participant, bf::TelemetryConfig{});
    subscriber =
        std::make_unique<bf::CommandSubscriber>(*participant, bf::CommandSubscriberConfig{});
    publisher->start();
    subscriber->start();
    if (devices != nullptr) {
      remote = std::make_unique<bf::RemoteDeviceLink>(*participant, devices->pointers());
      remote->start();
      std::fprintf(stderr, "bimanual_fw: the remote operator's devices come over DDS (%s)\n",
                   bf::topics::kRemoteDevice);
    }
    run.setTelemetry(&publisher->rings());
    run.addCommandSource(&subscriber->accepted());
    std::fprintf(stderr, "bimanual_fw: DDS domain %u (%s), %s\n", participant->domainId(),
                 participant->configSource().c_str(), participant->securitySource().c_str());
  }
  ~Dds() {
    if (remote) {
      remote->stop();
      const bf::RemoteLinkReport r = remote->report();
      std::fprintf(stderr,
                   "bimanual_fw: remote devices: %llu states taken, %llu refused%s%s, link lost "
                   "%llu (left) and %llu (right) times\n",
                   static_cast<unsigned long long>(r.states_taken),
                   static_cast<unsigned long long>(r.states_refused),
                   r.last_refusal.empty() ? "" : ", last: ", r.last_refusal.c_str(),
                   static_cast<unsigned long long>(r.link_losses[0]),
                   static_cast<unsigned long long>(r.link_losses[1]));
    }
    subscriber->stop();
    publisher->stop();
    const bf::CommandCounters c = subscriber->report().counters;
    std::fprintf(stderr, "bimanual_fw: station commands over DDS: %llu accepted, %llu rejected\n",
                 static_cast<unsigned long long>(c.accepted),
                 static_cast<unsigned long long>(c.rejected));
    if (secured) reportSecurity();
  }
  bool secured = false;

  // Who DDS Security kept out (security_monitor.hpp), at the end of the run.
  static void reportSecurity() {
    const bf::SecurityReport r = bf::SecurityMonitor::instance().report();
    std::fprintf(stderr,
                 "bimanual_fw: DDS Security: %zu remote participants authenticated; refused %zu "
                 "without security and %zu that did not authenticate (%llu failed handshakes)\n",
                 r.authenticated, r.unsecured_participants, r.unauthenticated,
                 static_cast<unsigned long long>(r.handshake_failures));
    for (const std::string& line : r.refused) {
      std::fprintf(stderr, "bimanual_fw: DDS Security refused: %s\n", line.c_str());
    }
  }
};

// What the run says before it starts: what the URDF loader warned of, the values of sim.yaml it
// replaces (Scenario::overrides) and the steps of the real-time setup that were not permitted.
std::vector<std::string> startupWarnings(const bf::FwOptions& opt, const bf::Scenario& scenario,
                                         bf::Run& run) {
  std::vector<std::string> warnings = run.modelWarnings();
  if (opt.run.backend == bf::Backend::kSim) {
    warnings.insert(warnings.end(), scenario.overrides.begin(), scenario.overrides.end());
  }
  if (!opt.fast) {
    const bf::LoopConfig& loop = scenario.system.loop;
    for (auto& w : bf::setupRealtime({loop.lock_memory, loop.fifo_priority, loop.cpu}).warnings) {
      warnings.push_back(w);
    }
  }
  for (const auto& w : warnings) std::fprintf(stderr, "bimanual_fw: warning: %s\n", w.c_str());
  if (run.sim() != nullptr) {
    for (const auto& n : run.sim()->world->notes()) {
      std::fprintf(stderr, "bimanual_fw: note: %s\n", n.c_str());
    }
  }
  return warnings;
}

int run(const bf::FwOptions& opt) {
  bf::Scenario scenario = bf::loadScenario(opt.scenario);
  if (opt.seed) scenario.sim.seed = *opt.seed;
  if (opt.duration) scenario.duration = *opt.duration;
  if (opt.overrun_cycles) scenario.system.safety.overrun_cycles = *opt.overrun_cycles;
  const auto remote =
      opt.remote_haptics ? std::make_unique<RemoteDevices>(scenario.system.remote) : nullptr;
  bf::RunOptions run_options = opt.run;
  if (remote) {
    for (std::size_t h = 0; h < 2; ++h) run_options.haptics[h] = remote->devices[h].get();
  }
  bf::Run run(scenario, run_options);
  auto dds = opt.dds ? std::make_unique<Dds>(opt.dds_options, scenario.system, run, remote.get())
                     : nullptr;
  const std::vector<std::string> warnings = startupWarnings(opt, scenario, run);
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  run.execute(opt.fast, g_stop);
  dds.reset();
  bf::RunFacts facts = run.facts();
  facts.warnings = warnings;
  const bf::RunSummary summary = bf::summarize(facts, run.loop(), run.motionWatch());
  if (!opt.summary.empty()) bf::writeJson(summary, opt.summary);
  if (!opt.csv_dir.empty()) run.csv().write(opt.csv_dir);
  bf::printHumanSummary(summary, stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const bf::FwOptions options = bf::parseFwOptions(argc, argv);
  try {
    return run(options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bimanual_fw: error: %s\n", e.what());
    return 1;
  }
}
