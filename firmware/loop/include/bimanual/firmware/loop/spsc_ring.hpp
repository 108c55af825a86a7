// A preallocated, lock-free single-producer/single-consumer ring of trivially copyable elements.
//
// The real-time thread is the producer: tryPush() never blocks, never allocates and never calls
// into the OS; a full ring rejects the element and counts a drop, so a slow or stalled consumer
// can cost data but never time. Storage is allocated once in the constructor (init phase).
// Exactly one thread may push and exactly one (other) thread may pop.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace bimanual::firmware {

template <typename T>
class SpscRing {
  static_assert(std::is_trivially_copyable_v<T>, "SpscRing elements are copied with plain stores");

 public:
  // capacity: number of elements the ring can hold; must be a power of two >= 2 so that the
  // index wrap is a mask. Throws std::runtime_error otherwise (init-time only).
  explicit SpscRing(std::size_t capacity)
      : capacity_(capacity), mask_(capacity - 1), slots_(makeSlots(capacity)) {}

  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  // Producer only. Returns false (and counts a drop) when the ring is full.
  bool tryPush(const T& value) noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_cache_ >= capacity_) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (head - tail_cache_ >= capacity_) {
        // Only the producer writes drops_; relaxed load+store avoids a locked RMW on the RT path.
        drops_.store(drops_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
        return false;
      }
    }
    slots_[head & mask_] = value;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  // Consumer only. Returns false when the ring is empty.
  bool tryPop(T& out) noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_cache_) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (tail == head_cache_) return false;
    }
    out = slots_[tail & mask_];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  std::size_t capacity() const noexcept { return capacity_; }
  // Elements pushed and not yet popped; exact only when both sides are quiet.
  std::size_t sizeApprox() const noexcept {
    const std::uint64_t head = head_.load(std::memory_order_acquire);
    const std::uint64_t tail = tail_.load(std::memory_order_acquire);
    return static_cast<std::size_t>(head - tail);
  }
  // Elements rejected because the ring was full (any thread may read).
  std::uint64_t drops() const noexcept { return drops_.load(std::memory_order_relaxed); }
  // Elements accepted by tryPush so far (any thread may read).
  std::uint64_t pushed() const noexcept { return head_.load(std::memory_order_relaxed); }

 private:
  static std::unique_ptr<T[]> makeSlots(std::size_t capacity) {
    if (capacity < 2 || (capacity & (capacity - 1)) != 0) {
      throw std::runtime_error("SpscRing capacity must be a power of two >= 2, got " +
                               std::to_string(capacity));
    }
    return std::make_unique<T[]>(capacity);
  }

  static constexpr std::size_t kLine = 64;  // keep producer and consumer state on separate lines

  const std::size_t capacity_;
  const std::uint64_t mask_;
  std::unique_ptr<T[]> slots_;
  alignas(kLine) std::atomic<std::uint64_t> head_{0};  // written by the producer
  std::uint64_t tail_cache_ = 0;                       // producer's last view of tail_
  std::atomic<std::uint64_t> drops_{0};                // written by the producer
  alignas(kLine) std::atomic<std::uint64_t> tail_{0};  // written by the consumer
  std::uint64_t head_cache_ = 0;                       // consumer's last view of head_
};

}  // namespace bimanual::firmware
