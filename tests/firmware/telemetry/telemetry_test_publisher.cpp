// Test peer: a stand-in for the RT loop that pushes synthetic TelemetrySamples through the real
// ring + TelemetryPublisher at a fixed rate (absolute deadlines), then prints its counters.
//
//   telemetry_test_publisher --domain N --rate HZ --duration S [--decimation A,O,S,L] [--ring N]
//                            [--wait-subscribers K] [--events N]
// Output (one line): "stats key=value ..." with offered/pushed/skipped/dropped/writes and the
// publisher thread's CPU time, plus the producer's push-call durations (reported, not asserted).
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "bimanual/firmware/cli/args.hpp"
#include "bimanual/firmware/cli/values.hpp"
#include "bimanual/firmware/telemetry/telemetry_publisher.hpp"
#include "bimanual/hal/clock.hpp"

using namespace bimanual::firmware;

namespace {
void fill(TelemetrySample& s, std::uint64_t cycle, std::int64_t stamp) {
  const double t = static_cast<double>(cycle) * 1e-3;
  s.cycle = cycle;
  s.stamp_ns = stamp;
  s.mode = bimanual::Mode::kBimanual;
  for (std::size_t a = 0; a < bimanual::hal::kArmCount; ++a) {
    for (std::size_t j = 0; j < bimanual::hal::kArmJoints; ++j) {
      const double phase = static_cast<double>(j) + 3.0 * static_cast<double>(a);
      s.arms[a].q[j] = 0.5 * std::sin(t + phase);
      s.arms[a].dq[j] = 0.5 * std::cos(t + phase);
      s.arms[a].tau_limit[j] = j < 4 ? 87.0 : 12.0;
      s.arms[a].tau_commanded[j] = 0.6 * s.arms[a].tau_limit[j] * std::sin(2.0 * t + phase);
      s.arms[a].tau_measured[j] = s.arms[a].tau_commanded[j] + 0.1;
    }
  }
  s.object.position_commanded_W = {0.5 + 0.1 * std::sin(t), 0.0, 0.4};
  s.object.position_adapted_W = {0.5 + 0.09 * std::sin(t), 0.0, 0.4 + 0.005 * std::cos(t)};
  s.object.wrench_left_C = {0, 0, 0, 2.0 * std::sin(t), 1.0, 20.0};
  s.object.wrench_right_C = {0, 0, 0, -2.0 * std::sin(t), -1.0, 20.0};
  s.object.friction_mu = 0.5;
  s.seiko.solve_time_us = 80.0;
  s.seiko.iterations = 7;
  s.seiko.active_constraints = 2;
  s.seiko.equilibrium_residual = 1e-9;
  s.loop.cycle_time_us = 150.0;
}

struct Options {
  DdsOptions dds;
  double rate = 1000.0;
  double duration = 2.0;
  TelemetryConfig config;
  std::uint32_t wait_subscribers = 0;
  int events = 0;
};

// The peer's flags, checked as the tools check theirs (cli::Args); throws std::invalid_argument.
Options parseOptions(int argc, char** argv) {
  namespace cli = bimanual::cli;
  const cli::Args args(argc, argv,
                       cli::withFlags({{"--rate", true},
                                       {"--duration", true},
                                       {"--ring", true},
                                       {"--wait-subscribers", true},
                                       {"--events", true},
                                       {"--decimation", true}},
                                      kDdsFlags));
  Options o;
  o.config.decimation = {1, 1, 1, 10};
  o.dds = ddsOptionsFrom(args, o.dds);
  o.rate = cli::numberIn("--rate", args.value("--rate", "1000"), 1.0, 100000.0);
  o.duration = cli::duration("--duration", args.value("--duration", "2"), 3600.0);
  if (args.has("--ring")) {
    o.config.sample_ring_capacity =
        static_cast<std::size_t>(cli::integer("--ring", args.value("--ring"), 1, 1000000));
  }
  o.wait_subscribers = static_cast<std::uint32_t>(
      cli::integer("--wait-subscribers", args.value("--wait-subscribers", "0"), 0, 100));
  o.events = static_cast<int>(cli::integer("--events", args.value("--events", "0"), 0, 1000000));
  if (args.has("--decimation")) {
    std::stringstream ss(args.value("--decimation"));
    std::vector<std::uint32_t> d;
    for (std::string x; std::getline(ss, x, ',');) {
      d.push_back(static_cast<std::uint32_t>(cli::integer("--decimation", x, 0, 1000000)));
    }
    if (d.size() != 4) throw std::invalid_argument("--decimation needs A,O,S,L");
    o.config.decimation = {d[0], d[1], d[2], d[3]};
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  try {
    o = parseOptions(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "telemetry_test_publisher: " << e.what() << "\n";
    return 2;
  }
  const DdsOptions& dds = o.dds;
  const double rate = o.rate;
  const double duration = o.duration;
  const TelemetryConfig& config = o.config;
  const std::uint32_t wait_subscribers = o.wait_subscribers;
  const int events = o.events;
  DdsParticipant participant(dds);
  TelemetryPublisher publisher(participant, config);
  // Wait (bounded) for the expected subscribers so that no sample is written before they match.
  const auto wait_end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (publisher.matchedReaders() < wait_subscribers &&
         std::chrono::steady_clock::now() < wait_end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const std::uint32_t matched = publisher.matchedReaders();
  publisher.start();

  const auto cycles = static_cast<std::uint64_t>(std::llround(rate * duration));
  const auto period_ns = static_cast<std::int64_t>(1e9 / rate);
  std::vector<std::int64_t> push_ns(cycles);  // preallocated before the timed loop
  TelemetrySample sample;
  std::int64_t deadline = bimanual::hal::monotonicNs();
  const std::int64_t t0 = deadline;
  for (std::uint64_t c = 0; c < cycles; ++c) {
    deadline += period_ns;
    bimanual::hal::sleepUntilNs(deadline);
    fill(sample, c, bimanual::hal::monotonicNs());
    const std::int64_t before = bimanual::hal::monotonicNs();
    publisher.rings().push(sample);
    if (events > 0 && c % (cycles / static_cast<std::uint64_t>(events) + 1) == 0) {
      EventSample e;
      e.cycle = c;
      e.stamp_ns = before;
      setEventText(e, "test event");
      publisher.rings().pushEvent(e);
    }
    push_ns[c] = bimanual::hal::monotonicNs() - before;
  }
  const double wall_s = static_cast<double>(bimanual::hal::monotonicNs() - t0) * 1e-9;
  // Give the publisher thread a moment to drain, then let reliable delivery finish.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  publisher.stop();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const TelemetryStats s = publisher.stats();
  std::sort(push_ns.begin(), push_ns.end());
  auto pct = [&](double p) {
    return push_ns.empty()
               ? 0
               : push_ns[std::min(
                     push_ns.size() - 1,
                     static_cast<std::size_t>(p * static_cast<double>(push_ns.size())))];
  };
  std::printf(
      "stats offered=%llu pushed=%llu skipped=%llu dropped=%llu drained=%llu writes=%llu "
      "write_errors=%llu events=%llu matched=%u wall_s=%.3f publisher_cpu_ms=%.3f "
      "publisher_cpu_pct=%.2f push_ns_p50=%lld push_ns_p99=%lld push_ns_max=%lld\n",
      static_cast<unsigned long long>(cycles), static_cast<unsigned long long>(s.samples_pushed),
      static_cast<unsigned long long>(s.samples_skipped),
      static_cast<unsigned long long>(s.samples_dropped),
      static_cast<unsigned long long>(s.samples_drained), static_cast<unsigned long long>(s.writes),
      static_cast<unsigned long long>(s.write_errors),
      static_cast<unsigned long long>(s.events_pushed), matched, wall_s,
      static_cast<double>(s.publisher_cpu_ns) * 1e-6,
      100.0 * static_cast<double>(s.publisher_cpu_ns) * 1e-9 / wall_s,
      static_cast<long long>(pct(0.5)), static_cast<long long>(pct(0.99)),
      static_cast<long long>(push_ns.empty() ? 0 : push_ns.back()));
  return 0;
}
