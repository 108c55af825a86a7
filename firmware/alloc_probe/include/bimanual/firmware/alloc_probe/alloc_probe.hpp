// Heap allocation counter, for proving that real-time code never allocates.
//
// Counting is per thread: arming counts the allocations made by the calling thread only, so the
// real-time thread can be checked while other threads (DDS publisher, logging) allocate freely.
// Linking bimanual_alloc_probe into an executable interposes malloc/calloc/realloc/free,
// aligned allocation and (through malloc) operator new. Counting is off until armed, so init code
// may allocate freely. Under AddressSanitizer the probe uses the sanitizer's allocation hooks
// instead of interposing (ASan owns malloc).
#pragma once

#include <cstdint>

namespace bimanual::rt {

// Starts counting allocations made by the calling thread from now on.
void armAllocationCounter();
// Temporarily excludes a section from the count (e.g. the simulated plant's physics step, which
// stands in for the real world and is not part of the controller). Calling thread only.
void pauseAllocationCounter();
void resumeAllocationCounter();
// Stops counting; returns the number of allocations since the last arm.
std::uint64_t disarmAllocationCounter();
// Allocations counted so far since the last arm (counter keeps running).
std::uint64_t allocationsSinceArm();
// True when the probe is linked and working in this process (false only in a broken build).
bool allocationProbeActive();

// RAII: counts allocations in a scope.
class AllocationScope {
 public:
  AllocationScope() { armAllocationCounter(); }
  ~AllocationScope() { disarmAllocationCounter(); }
  AllocationScope(const AllocationScope&) = delete;
  AllocationScope& operator=(const AllocationScope&) = delete;
  std::uint64_t count() const { return allocationsSinceArm(); }
};

}  // namespace bimanual::rt
