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
#include <string>
#include <thread>
#include <vector>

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
}  // namespace

int main(int argc, char** argv) {
  DdsOptions dds;
  double rate = 1000.0;
  double duration = 2.0;
  TelemetryConfig config;
  config.decimation = {1, 1, 1, 10};
  std::uint32_t wait_subscribers = 0;
  int events = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (parseDdsOption(argc, argv, i, dds)) continue;
    const std::string v = i + 1 < argc ? argv[++i] : "";
    if (arg == "--rate")
      rate = std::stod(v);
    else if (arg == "--duration")
      duration = std::stod(v);
    else if (arg == "--ring")
      config.sample_ring_capacity = std::stoul(v);
    else if (arg == "--wait-subscribers")
      wait_subscribers = static_cast<std::uint32_t>(std::stoul(v));
    else if (arg == "--events")
      events = std::stoi(v);
    else if (arg == "--decimation") {
      std::stringstream ss(v);
      std::vector<std::uint32_t> d;
      for (std::string x; std::getline(ss, x, ',');)
        d.push_back(static_cast<std::uint32_t>(std::stoul(x)));
      if (d.size() != 4) {
        std::cerr << "--decimation needs A,O,S,L\n";
        return 2;
      }
      config.decimation = {d[0], d[1], d[2], d[3]};
    } else {
      std::cerr << "unknown argument " << arg << "\n";
      return 2;
    }
  }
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
