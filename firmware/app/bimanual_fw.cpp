// bimanual_fw: the controller's main program.
//
//   bimanual_fw --backend sim --scenario FILE [--fast] [--no-seiko] [--summary OUT.json]
//               [--csv DIR] [--seed N] [--duration S] [--dds] [--domain N] [--dds-config FILE]
//   bimanual_fw --backend can --scenario FILE [--interfaces A,B,C,D] [same options, no --fast]
//
// Init phase: configuration, models, the backend, every object and buffer (firmware/run's Run).
// Real-time phase: Run::execute, whose cycles neither allocate, lock, throw nor do I/O (counted
// by the allocation probe on this thread). Shutdown: summary, CSV.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>

#include "bimanual/firmware/config/scenario.hpp"
#include "bimanual/firmware/report/summary.hpp"
#include "bimanual/firmware/rt/rt_setup.hpp"
#include "bimanual/firmware/run/run.hpp"
#include "bimanual/firmware/telemetry/commands_subscriber.hpp"
#include "bimanual/firmware/telemetry/telemetry_publisher.hpp"
#include "options.hpp"

namespace bf = bimanual::firmware;

namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

// Telemetry out of the loop's rings and validated station commands into it, over DDS.
struct Dds {
  std::unique_ptr<bf::DdsParticipant> participant;
  std::unique_ptr<bf::TelemetryPublisher> publisher;
  std::unique_ptr<bf::CommandSubscriber> subscriber;

  Dds(bf::DdsOptions options, const bf::SystemConfig& system, bf::Run& run) {
    if (options.config.empty() && std::getenv("CYCLONEDDS_URI") == nullptr) {
      options.config = system.dds_config_path;
    }
    participant = std::make_unique<bf::DdsParticipant>(options);
    publisher = std::make_unique<bf::TelemetryPublisher>(*participant, bf::TelemetryConfig{});
    subscriber =
        std::make_unique<bf::CommandSubscriber>(*participant, bf::CommandSubscriberConfig{});
    publisher->start();
    subscriber->start();
    run.setTelemetry(&publisher->rings());
    run.addCommandSource(&subscriber->accepted());
    std::fprintf(stderr, "bimanual_fw: DDS domain %u (%s)\n", participant->domainId(),
                 participant->configSource().c_str());
  }
  ~Dds() {
    subscriber->stop();
    publisher->stop();
  }
};

std::vector<std::string> setupRealtime(const bf::LoopConfig& loop) {
  bf::RtSettings settings;
  settings.lock_memory = loop.lock_memory;
  settings.fifo_priority = loop.fifo_priority;
  settings.cpu = loop.cpu;
  std::vector<std::string> warnings = bf::setupRealtime(settings).warnings;
  for (const auto& w : warnings) std::fprintf(stderr, "bimanual_fw: warning: %s\n", w.c_str());
  return warnings;
}

// The values of sim.yaml the run replaces (Scenario::overrides), said before the run starts.
std::vector<std::string> reportOverrides(const bf::Scenario& scenario) {
  for (const auto& w : scenario.overrides) std::fprintf(stderr, "bimanual_fw: warning: %s\n", w.c_str());
  return scenario.overrides;
}

int run(const bf::FwOptions& opt) {
  bf::Scenario scenario = bf::loadScenario(opt.scenario);
  if (opt.seed) scenario.sim.seed = *opt.seed;
  if (opt.duration) scenario.duration = *opt.duration;
  if (opt.overrun_cycles) scenario.system.safety.overrun_cycles = *opt.overrun_cycles;
  bf::Run run(scenario, opt.run);
  std::unique_ptr<Dds> dds;
  if (opt.dds) dds = std::make_unique<Dds>(opt.dds_options, scenario.system, run);
  std::vector<std::string> warnings;
  if (opt.run.backend == bf::Backend::kSim) warnings = reportOverrides(scenario);
  if (!opt.fast) {
    for (const std::string& w : setupRealtime(scenario.system.loop)) warnings.push_back(w);
  }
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
