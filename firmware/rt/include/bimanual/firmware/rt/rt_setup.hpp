// Real-time process setup for the control thread: memory locking, SCHED_FIFO priority and CPU
// affinity. Each step is attempted; what the system does not permit is reported as a warning
// (a laptop simulation run is not a failure), never silently ignored.
#pragma once

#include <string>
#include <vector>

namespace bimanual::firmware {

struct RtSettings {
  bool lock_memory = true;  // mlockall(MCL_CURRENT | MCL_FUTURE)
  int fifo_priority = 80;   // SCHED_FIFO priority of the calling thread; 0 = leave the scheduler
  int cpu = -1;             // pin the calling thread to this CPU; -1 = no pinning
  std::size_t prefault_stack_bytes = 512 * 1024;  // touch this much stack so it is resident
};

struct RtSetupReport {
  bool memory_locked = false;
  bool fifo = false;
  bool pinned = false;
  std::vector<std::string> warnings;  // one line per step that was not permitted
};

// Applies `settings` to the calling thread. Init-time only (allocates for the report).
RtSetupReport setupRealtime(const RtSettings& settings);

}  // namespace bimanual::firmware
