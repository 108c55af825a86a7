// The loop's real-time support (firmware/rt): latency and count histogram quantiles and overflow,
// and the periodic clock's fast mode and overrun accounting.
#include <gtest/gtest.h>

#include "bimanual/firmware/rt/latency_histogram.hpp"
#include "bimanual/firmware/rt/periodic_clock.hpp"
#include "bimanual/hal/clock.hpp"

namespace bimanual::firmware {
namespace {

TEST(LatencyHistogram, QuantilesOfAKnownDistribution) {
  LatencyHistogram h;
  for (int i = 0; i < 100; ++i) h.add(i + 0.5);  // one sample in each of the bins 0..99
  EXPECT_EQ(h.count(), 100u);
  EXPECT_DOUBLE_EQ(h.quantile(0.5), 50.0);
  EXPECT_DOUBLE_EQ(h.quantile(0.99), 99.0);
  EXPECT_DOUBLE_EQ(h.max(), 99.5);
}

TEST(LatencyHistogram, OverflowReportsTheExactMaximum) {
  LatencyHistogram h;
  h.add(1.0);
  h.add(123456.0);
  EXPECT_DOUBLE_EQ(h.quantile(1.0), 123456.0);
  h.add(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(h.count(), 3u) << "NaN is counted in the first bin, never poisons the max";
  EXPECT_DOUBLE_EQ(h.max(), 123456.0);
}

// SQP iterations per cycle: exact quantiles of small integers, values beyond N kept in N.
TEST(CountHistogram, QuantilesMaxAndMeanOfSmallCounts) {
  CountHistogram<8> h;
  EXPECT_EQ(h.quantile(0.5), 0);
  EXPECT_EQ(h.max(), 0);
  for (int i = 0; i < 98; ++i) h.add(1);
  h.add(3);
  h.add(20);  // beyond N: counted in N
  EXPECT_EQ(h.count(), 100u);
  EXPECT_EQ(h.quantile(0.5), 1);
  EXPECT_EQ(h.quantile(0.99), 3);
  EXPECT_EQ(h.max(), 8);
  EXPECT_DOUBLE_EQ(h.mean(), (98.0 + 3.0 + 8.0) / 100.0);
}

TEST(PeriodicClock, FastModeAdvancesSimulatedTimeExactly) {
  PeriodicClock clock(1000000, /*fast=*/true);
  clock.start();
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(clock.waitNext(), 0);
  EXPECT_EQ(clock.cycleTimeNs(), 1000LL * 1000000LL);
  EXPECT_EQ(clock.overruns(), 0u);
}

TEST(PeriodicClock, AnOverrunIsCountedAndTheDeadlineMovesOn) {
  PeriodicClock clock(1000000, /*fast=*/false);
  clock.start();
  const std::int64_t until = hal::monotonicNs() + 3500000;  // busy 3.5 periods
  while (hal::monotonicNs() < until) {
  }
  EXPECT_GT(clock.waitNext(), 0);
  EXPECT_EQ(clock.overruns(), 1u);
  EXPECT_GE(clock.missedCycles(), 2u);
}

}  // namespace
}  // namespace bimanual::firmware
