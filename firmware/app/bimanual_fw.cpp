// bimanual_fw: the controller's main program (usage: options.cpp, or --help).
// Init phase: configuration, models, the backend, every object and buffer (firmware/run's Run).
// Real-time phase: Run::execute, whose cycles neither allocate, lock, throw nor do I/O (counted
// by the allocation probe on this thread). Shutdown: summary, CSV.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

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

// What the run says before it starts: the values of sim.yaml it replaces (Scenario::overrides)
// and the steps of the real-time setup that were not permitted.
std::vector<std::string> startupWarnings(const bf::FwOptions& opt, const bf::Scenario& scenario) {
  std::vector<std::string> warnings;
  if (opt.run.backend == bf::Backend::kSim) warnings = scenario.overrides;
  if (!opt.fast) {
    const bf::LoopConfig& loop = scenario.system.loop;
    for (auto& w : bf::setupRealtime({loop.lock_memory, loop.fifo_priority, loop.cpu}).warnings) {
      warnings.push_back(w);
    }
  }
  for (const auto& w : warnings) std::fprintf(stderr, "bimanual_fw: warning: %s\n", w.c_str());
  return warnings;
}

int run(const bf::FwOptions& opt) {
  bf::Scenario scenario = bf::loadScenario(opt.scenario);
  if (opt.seed) scenario.sim.seed = *opt.seed;
  if (opt.duration) scenario.duration = *opt.duration;
  if (opt.overrun_cycles) scenario.system.safety.overrun_cycles = *opt.overrun_cycles;
  bf::Run run(scenario, opt.run);
  auto dds = opt.dds ? std::make_unique<Dds>(opt.dds_options, scenario.system, run) : nullptr;
  const std::vector<std::string> warnings = startupWarnings(opt, scenario);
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
