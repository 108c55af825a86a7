// Process-wide heap allocation counter, for proving that real-time code never allocates.
//
// Linking bimanual_alloc_probe into an executable interposes malloc/calloc/realloc/free,
// aligned allocation and (through malloc) operator new. Counting is off until armed, so init code
// may allocate freely. Under AddressSanitizer the probe uses the sanitizer's allocation hooks
// instead of interposing (ASan owns malloc).
#pragma once

#include <cstdint>

namespace bimanual::rt {

// Starts counting allocations made by any thread from now on.
void armAllocationCounter();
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
