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
      "  --duration S      measure for S seconds (default 10)\n"
      "  --loops N         measure N cycles instead (cyclictest -l)\n"
      "  --interval US     period in µs (default 1000 = the loop's 1 kHz)\n"
      "  --priority P      SCHED_FIFO priority (default 80 as in config/bimanual.yaml;\n"
      "                    0 = leave the scheduler)\n"
      "  --cpu N           pin to CPU N (default: no pinning)\n"
      "  --no-mlock        do not mlockall\n"
      "  --dma-latency US  hold /dev/cpu_dma_latency at US while measuring (cyclictest\n"
      "                    does this with 0 unless --default-system; default: do not)\n",
      error.empty() ? "" : "bimanual_latency: ", error.empty() ? "" : (error + "\n").c_str());
  std::exit(code);
}

long long toInt(const std::string& flag, const std::string& text, long long lo, long long hi) {
  try {
    return bimanual::cli::integer(flag, text, lo, hi);
  } catch (const std::invalid_argument& e) {
    usage(e.what());
  }
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(a + " needs a value");
      return argv[++i];
    };
    if (a == "--duration") {
      const std::string v = value();
      try {
        o.duration_s = bimanual::cli::numberIn(a, v, 0.0, 86400.0);
      } catch (const std::invalid_argument& e) {
        usage(e.what());
      }
      if (!(o.duration_s > 0.0)) usage(a + ": '" + v + "' must be > 0 s");
    } else if (a == "--loops") {
      o.loops = toInt(a, value(), 1, std::numeric_limits<std::int32_t>::max());
    } else if (a == "--interval") {
      o.interval_us = static_cast<long>(toInt(a, value(), 50, 1000000));
    } else if (a == "--priority") {
      o.priority = static_cast<int>(toInt(a, value(), 0, 99));
    } else if (a == "--cpu") {
      o.cpu = static_cast<int>(toInt(a, value(), 0, CPU_SETSIZE - 1));
    } else if (a == "--no-mlock") {
      o.mlock = false;
    } else if (a == "--dma-latency") {
      o.dma_latency_us = static_cast<int>(toInt(a, value(), 0, 1000000));
    } else if (a == "--quiet" || a == "-q") {
      o.quiet = true;
    } else if (a == "--help" || a == "-h") {
      usage("", 0);
    } else {
      usage("unknown option '" + a + "'");
    }
  }
  return o;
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
