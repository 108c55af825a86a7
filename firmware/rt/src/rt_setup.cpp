#include "bimanual/firmware/rt/rt_setup.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace bimanual::firmware {
namespace {

std::string why(const char* what, int err) { return std::string(what) + ": " + std::strerror(err); }

// Touches the stack once so the loop never page-faults on it.
void prefaultStack(std::size_t bytes) {
  constexpr std::size_t kChunk = 4096;
  unsigned char buffer[kChunk];
  for (std::size_t i = 0; i < kChunk; ++i) buffer[i] = 0;
  __asm__ __volatile__("" : : "r"(buffer) : "memory");  // keep the writes
  if (bytes > kChunk) prefaultStack(bytes - kChunk);
}

}  // namespace

RtSetupReport setupRealtime(const RtSettings& settings) {
  RtSetupReport report;
  if (settings.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      report.memory_locked = true;
    } else {
      report.warnings.push_back(why("mlockall failed (raise RLIMIT_MEMLOCK, see README)", errno));
    }
  }
  prefaultStack(settings.prefault_stack_bytes);
  if (settings.fifo_priority > 0) {
    sched_param param{};
    param.sched_priority = settings.fifo_priority;
    const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
    if (err == 0) {
      report.fifo = true;
    } else {
      report.warnings.push_back(
          why("SCHED_FIFO not permitted (needs CAP_SYS_NICE or rtprio limit)", err));
    }
  }
  if (settings.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(settings.cpu, &set);
    const int err = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
    if (err == 0) {
      report.pinned = true;
    } else {
      report.warnings.push_back(why("CPU affinity not applied", err));
    }
  }
  return report;
}

}  // namespace bimanual::firmware
