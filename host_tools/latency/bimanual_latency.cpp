// bimanual_latency: wake-up latency of the firmware's periodic clock, to compare with cyclictest.
//
//   bimanual_latency [--duration S | --loops N] [--interval US] [--priority P] [--cpu N]
//                    [--no-mlock] [--dma-latency US] [--quiet]
//
// Runs exactly the loop's timing machinery (PeriodicClock: absolute deadlines on CLOCK_MONOTONIC,
// clock_nanosleep TIMER_ABSTIME) after exactly the loop's real-time setup (setupRealtime:
// mlockall, SCHED_FIFO, affinity), with an empty cycle body as cyclictest has. Latency = time of
// wake-up minus the deadline, the same quantity cyclictest measures. The summary line follows
// cyclictest's format (T:/P:/I:/C:/Min:/Act:/Avg:/Max:, integer µs) with P50:/P99: added from the
// loop's LatencyHistogram (1 µs bins; a quantile is the upper edge of its bin).
#include <fcntl.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "bimanual/firmware/cli/args.hpp"
#include "bimanual/firmware/cli/values.hpp"
#include "bimanual/firmware/rt/latency_histogram.hpp"
#include "bimanual/firmware/rt/periodic_clock.hpp"
#include "bimanual/firmware/rt/rt_setup.hpp"

namespace bf = bimanual::firmware;

namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

struct Options {
  double duration_s = 10.0;
  long long loops = -1;  // overrides duration_s when set
  long interval_us = 1000;
  int priority = 80;
  int cpu = -1;
  bool mlock = true;
  int dma_latency_us = -1;  // -1: leave power management alone (as the firmware does)
  bool quiet = false;
};

[[noreturn]] void usage(const std::string& error, int code = 2) {
  std::fprintf(
      code == 0 ? stdout : stderr,
      "%s%s"
      "usage: bimanual_latency [--duration S | --loops N] [--interval US] [--priority P]\n"
      "                        [--cpu N] [--no-mlock] [--dma-latency US] [--quiet]\n"
      "  --duration S      measure for S seconds, 0 < S <= 86400 (default 10)\n"
      "  --loops N         measure N cycles instead, 1..2^31-1 (cyclictest -l)\n"
      "  --interval US     period in µs, 50..1000000 (default 1000 = the loop's 1 kHz)\n"
      "  --priority P      SCHED_FIFO priority 0..99 (default 80 as in config/bimanual.yaml;\n"
      "                    0 = leave the scheduler)\n"
      "  --cpu N           pin to CPU N, 0..CPU_SETSIZE-1 (default: no pinning)\n"
      "  --no-mlock        do not mlockall\n"
      "  --dma-latency US  hold /dev/cpu_dma_latency at US, 0..1000000, while measuring\n"
      "                    (cyclictest does this with 0 unless --default-system; default: do not)\n"
      "  --quiet, -q       only the summary lines, no set-up lines\n",
      error.empty() ? "" : "bimanual_latency: ", error.empty() ? "" : (error + "\n").c_str());
  std::exit(code);
}

const std::vector<bimanual::cli::Flag> kFlags = {
    {"--duration", true},    {"--loops", true},  {"--interval", true},
    {"--priority", true},    {"--cpu", true},    {"--no-mlock", false},
    {"--dma-latency", true}, {"--quiet", false}, {"-q", false}};

// Throws std::invalid_argument naming the flag.
Options parseFlags(const bimanual::cli::Args& args) {
  namespace cli = bimanual::cli;
  Options o;
  if (args.has("--duration") && args.has("--loops")) {
    throw std::invalid_argument("--duration and --loops both say how long: give one");
  }
  if (args.has("--duration")) {
    o.duration_s = cli::duration("--duration", args.value("--duration"), 86400.0);
  }
  if (args.has("--loops")) {
    o.loops =
        cli::integer("--loops", args.value("--loops"), 1, std::numeric_limits<std::int32_t>::max());
  }
  auto integer = [&](const char* flag, long long fallback, long long lo, long long hi) {
    return args.has(flag) ? cli::integer(flag, args.value(flag), lo, hi) : fallback;
  };
  o.interval_us = static_cast<long>(integer("--interval", o.interval_us, 50, 1000000));
  o.priority = static_cast<int>(integer("--priority", o.priority, 0, 99));
  o.cpu = static_cast<int>(integer("--cpu", o.cpu, 0, CPU_SETSIZE - 1));
  o.dma_latency_us = static_cast<int>(integer("--dma-latency", o.dma_latency_us, 0, 1000000));
  o.mlock = !args.has("--no-mlock");
  if (args.has("--quiet") && args.has("-q")) {
    throw std::invalid_argument("--quiet is given twice (as -q)");
  }
  o.quiet = args.has("--quiet") || args.has("-q");
  return o;
}

Options parse(int argc, char** argv) {
  try {
    const bimanual::cli::Args args(argc, argv, kFlags);
    if (args.help()) usage("", 0);
    return parseFlags(args);
  } catch (const std::invalid_argument& e) {
    usage(e.what());
  }
}

// PM QoS request: the kernel honours it while the file stays open.
int holdDmaLatency(int us) {
  const int fd = open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
  if (fd < 0) {
    std::fprintf(stderr, "bimanual_latency: warning: /dev/cpu_dma_latency: %s\n",
                 std::strerror(errno));
    return -1;
  }
  const std::int32_t value = us;
  if (write(fd, &value, sizeof(value)) != static_cast<ssize_t>(sizeof(value))) {
    std::fprintf(stderr, "bimanual_latency: warning: writing /dev/cpu_dma_latency: %s\n",
                 std::strerror(errno));
  }
  return fd;
}

struct Stats {
  bf::LatencyHistogram histogram;  // 80 kB: static storage below, not on the stack
  double min_us = std::numeric_limits<double>::infinity();
  double sum_us = 0.0;
  double last_us = 0.0;
};

Stats g_stats;

void measure(bf::PeriodicClock& clock, long long cycles, Stats& s) {
  clock.start();
  for (long long i = 0; i < cycles && g_stop == 0; ++i) {
    clock.waitNext();
    const double us = static_cast<double>(clock.wakeLatencyNs()) * 1e-3;
    s.histogram.add(us);
    s.min_us = std::min(s.min_us, us);
    s.sum_us += us;
    s.last_us = us;
  }
}

void report(const Options& o, const bf::PeriodicClock& clock, const Stats& s) {
  const std::uint64_t n = s.histogram.count();
  const auto us = [](double v) { return static_cast<long>(v); };  // truncation, as cyclictest
  std::printf(
      "T: 0 (%6ld) P:%2d I:%ld C:%8llu Min:%8ld Act:%5ld Avg:%5ld P50:%5ld P99:%5ld Max:%8ld\n",
      static_cast<long>(getpid()), o.priority, o.interval_us, static_cast<unsigned long long>(n),
      n ? us(s.min_us) : 0L, us(s.last_us), n ? us(s.sum_us / static_cast<double>(n)) : 0L,
      us(s.histogram.quantile(0.50)), us(s.histogram.quantile(0.99)), us(s.histogram.max()));
  std::printf("# overruns: %llu missed cycles: %llu\n",
              static_cast<unsigned long long>(clock.overruns()),
              static_cast<unsigned long long>(clock.missedCycles()));
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  const long long cycles =
      o.loops > 0 ? o.loops
                  : static_cast<long long>(o.duration_s * 1e6 / static_cast<double>(o.interval_us));

  bf::RtSettings rt;
  rt.lock_memory = o.mlock;
  rt.fifo_priority = o.priority;
  rt.cpu = o.cpu;
  const bf::RtSetupReport setup = bf::setupRealtime(rt);
  for (const auto& w : setup.warnings)
    std::fprintf(stderr, "bimanual_latency: warning: %s\n", w.c_str());
  const int dma_fd = o.dma_latency_us >= 0 ? holdDmaLatency(o.dma_latency_us) : -1;

  if (!o.quiet) {
    std::printf(
        "# bimanual_latency: PeriodicClock (CLOCK_MONOTONIC, clock_nanosleep TIMER_ABSTIME)\n");
    std::printf("# rt setup: mlockall %s, SCHED_FIFO %d %s, cpu %d %s, dma_latency %s\n",
                setup.memory_locked ? "yes" : "no", o.priority, setup.fifo ? "yes" : "no", o.cpu,
                setup.pinned ? "pinned" : "not pinned",
                dma_fd >= 0 ? std::to_string(o.dma_latency_us).c_str() : "untouched");
    std::fflush(stdout);
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);

  bf::PeriodicClock clock(static_cast<std::int64_t>(o.interval_us) * 1000, /*fast=*/false);
  measure(clock, cycles, g_stats);
  report(o, clock, g_stats);
  if (dma_fd >= 0) close(dma_fd);
  return g_stats.histogram.count() > 0 ? 0 : 1;
}
