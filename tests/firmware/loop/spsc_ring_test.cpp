// SpscRing: order, capacity, counted drops, wrap-around, no allocation, and a two-thread stress
// test that checks every element arrives exactly once and in order.
#include "bimanual/firmware/loop/spsc_ring.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <thread>
#include <vector>

#include "bimanual/firmware/alloc_probe/alloc_probe.hpp"
#include "bimanual/firmware/loop/telemetry_types.hpp"

namespace bimanual::firmware {
namespace {

struct Item {
  std::uint64_t seq;
  std::uint64_t check;  // seq * constant: catches torn or stale slots
  std::array<double, 14> payload;
};
constexpr std::uint64_t kCheck = 0x9E3779B97F4A7C15ull;

Item makeItem(std::uint64_t seq) {
  Item item{};
  item.seq = seq;
  item.check = seq * kCheck;
  item.payload.fill(static_cast<double>(seq));
  return item;
}

TEST(SpscRing, RejectsCapacityThatIsNotAPowerOfTwo) {
  EXPECT_THROW(SpscRing<int>(0), std::runtime_error);
  EXPECT_THROW(SpscRing<int>(1), std::runtime_error);
  EXPECT_THROW(SpscRing<int>(12), std::runtime_error);
  EXPECT_NO_THROW(SpscRing<int>(16));
}

TEST(SpscRing, PopsInPushOrderAndReportsEmpty) {
  SpscRing<int> ring(8);
  int out = -1;
  EXPECT_FALSE(ring.tryPop(out));
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(ring.tryPush(i));
  EXPECT_EQ(ring.sizeApprox(), 5u);
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(ring.tryPop(out));
    EXPECT_EQ(out, i);
  }
  EXPECT_FALSE(ring.tryPop(out));
  EXPECT_EQ(ring.drops(), 0u);
}

TEST(SpscRing, FullRingDropsAndCountsWithoutOverwriting) {
  SpscRing<int> ring(4);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(ring.tryPush(i));
  EXPECT_FALSE(ring.tryPush(100));
  EXPECT_FALSE(ring.tryPush(101));
  EXPECT_EQ(ring.drops(), 2u);
  EXPECT_EQ(ring.pushed(), 4u);
  int out = -1;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(ring.tryPop(out));
    EXPECT_EQ(out, i);  // the oldest data is kept; the rejected values never appear
  }
  EXPECT_TRUE(ring.tryPush(5));  // space again after popping
}

TEST(SpscRing, WrapsAroundManyTimes) {
  SpscRing<std::uint64_t> ring(4);
  std::uint64_t out = 0;
  for (std::uint64_t i = 0; i < 1000; ++i) {
    ASSERT_TRUE(ring.tryPush(i));
    ASSERT_TRUE(ring.tryPush(i + 1000000));
    ASSERT_TRUE(ring.tryPop(out));
    EXPECT_EQ(out, i);
    ASSERT_TRUE(ring.tryPop(out));
    EXPECT_EQ(out, i + 1000000);
  }
  EXPECT_EQ(ring.drops(), 0u);
}

TEST(SpscRing, PushAndPopAllocateNothing) {
  SpscRing<TelemetrySample> ring(8);
  TelemetrySample sample;
  TelemetrySample out;
  bimanual::rt::AllocationScope scope;
  for (int i = 0; i < 100; ++i) {
    sample.cycle = static_cast<std::uint64_t>(i);
    ring.tryPush(sample);
    ring.tryPush(sample);
    ring.tryPop(out);
  }
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_GT(ring.drops(), 0u);  // the loop overfilled the ring on purpose: drops are cheap too
}

// The producer retries when full, so nothing may be lost: the consumer must see 0..N-1 exactly
// once, in order, with intact payloads.
TEST(SpscRingStress, TwoThreadsNoLossNoDuplicationInOrder) {
  constexpr std::uint64_t kCount = 2000000;
  SpscRing<Item> ring(256);
  std::atomic<bool> go{false};
  std::thread producer([&] {
    while (!go.load()) {
    }
    for (std::uint64_t i = 0; i < kCount; ++i) {
      const Item item = makeItem(i);
      while (!ring.tryPush(item)) {
      }
    }
  });
  std::uint64_t expected = 0;
  std::uint64_t order_errors = 0;
  std::uint64_t corrupt = 0;
  go.store(true);
  Item item;
  while (expected < kCount) {
    if (!ring.tryPop(item)) continue;
    if (item.seq != expected) ++order_errors;
    if (item.check != item.seq * kCheck || item.payload[13] != static_cast<double>(item.seq)) {
      ++corrupt;
    }
    expected = item.seq + 1;
  }
  producer.join();
  EXPECT_EQ(order_errors, 0u);
  EXPECT_EQ(corrupt, 0u);
  EXPECT_FALSE(ring.tryPop(item));  // nothing extra (no duplicates)
  // Retries count as drops: the counter records every rejected push even if it is retried.
  EXPECT_EQ(ring.pushed(), kCount);
}

// The producer never retries (like the RT thread): every accepted element arrives once and in
// order, and accepted + dropped equals what was offered.
TEST(SpscRingStress, DroppingProducerKeepsOrderAndAccountsForEveryElement) {
  constexpr std::uint64_t kCount = 1000000;
  SpscRing<Item> ring(64);
  std::atomic<bool> done{false};
  std::uint64_t accepted = 0;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kCount; ++i) {
      if (ring.tryPush(makeItem(i))) ++accepted;
    }
    done.store(true);
  });
  std::uint64_t received = 0;
  std::uint64_t order_errors = 0;
  std::uint64_t corrupt = 0;
  std::int64_t last = -1;
  Item item;
  for (;;) {
    if (ring.tryPop(item)) {
      ++received;
      if (static_cast<std::int64_t>(item.seq) <= last) ++order_errors;
      if (item.check != item.seq * kCheck) ++corrupt;
      last = static_cast<std::int64_t>(item.seq);
    } else if (done.load()) {
      if (!ring.tryPop(item)) break;
      ++received;
      if (static_cast<std::int64_t>(item.seq) <= last) ++order_errors;
      last = static_cast<std::int64_t>(item.seq);
    }
  }
  producer.join();
  EXPECT_EQ(order_errors, 0u);
  EXPECT_EQ(corrupt, 0u);
  EXPECT_EQ(received, accepted);
  EXPECT_EQ(accepted + ring.drops(), kCount);
}

}  // namespace
}  // namespace bimanual::firmware
