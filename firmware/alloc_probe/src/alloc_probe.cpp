// See alloc_probe.hpp. glibc exports __libc_malloc and friends, so the interposed functions can
// forward to the real allocator without dlsym (which itself may allocate).
#include "bimanual/firmware/alloc_probe/alloc_probe.hpp"

#include <atomic>
#include <cstddef>
#include <cstdlib>

namespace {
// Per thread: the real-time thread counts its own allocations while other threads (a DDS
// publisher, a logger) allocate freely. initial-exec TLS in the executable needs no allocation,
// so it is safe to touch from inside malloc.
#define BIMANUAL_TLS thread_local __attribute__((tls_model("initial-exec")))
BIMANUAL_TLS bool t_armed = false;
BIMANUAL_TLS bool t_paused = false;
BIMANUAL_TLS std::uint64_t t_count = 0;
std::atomic<bool> g_seen_any{false};

inline void note() {
  g_seen_any.store(true, std::memory_order_relaxed);
  if (t_armed && !t_paused) ++t_count;
}
}  // namespace

namespace bimanual::rt {
void armAllocationCounter() {
  t_count = 0;
  t_paused = false;
  t_armed = true;
}
std::uint64_t disarmAllocationCounter() {
  t_armed = false;
  return t_count;
}
std::uint64_t allocationsSinceArm() { return t_count; }
void pauseAllocationCounter() { t_paused = true; }
void resumeAllocationCounter() { t_paused = false; }
bool allocationProbeActive() {
  // Any process has allocated by the time main runs; if the hooks never fired they are not wired.
  void* volatile p = std::malloc(1);
  std::free(p);
  return g_seen_any.load();
}
}  // namespace bimanual::rt

#if defined(__SANITIZE_ADDRESS__)
// From <sanitizer/allocator_interface.h>, which GCC's Debian packages do not ship (clang's do):
// the runtime is the same, so the declaration is enough.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace {
void onMalloc(const volatile void*, std::size_t) { note(); }
void onFree(const volatile void*) {}
struct HookInstaller {
  HookInstaller() { __sanitizer_install_malloc_and_free_hooks(onMalloc, onFree); }
} g_hooks;
}  // namespace
#else
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t size) {
  note();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  note();
  return __libc_calloc(n, size);
}
void* realloc(void* ptr, std::size_t size) {
  note();
  return __libc_realloc(ptr, size);
}
void free(void* ptr) { __libc_free(ptr); }
void* memalign(std::size_t alignment, std::size_t size) {
  note();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  note();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  note();
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}
}  // extern "C"
#endif
