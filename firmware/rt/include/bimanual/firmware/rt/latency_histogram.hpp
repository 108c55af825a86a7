// Fixed-size histogram of durations in microseconds (1 µs bins up to kMaxUs, then one overflow
// bin plus the exact maximum), so that p50/p99/max of cycle and solve times can be kept over a
// whole run without allocating or storing samples.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace bimanual::firmware {

// The bin holding quantile p (0 < p <= 1) of `count` events counted in `bins`: the first bin at
// which the running count reaches the quantile's rank (the last bin when they are inconsistent).
template <typename Count, std::size_t M>
int quantileBin(const std::array<Count, M>& bins, std::uint64_t count, double p) {
  const auto rank = static_cast<std::uint64_t>(p * static_cast<double>(count - 1)) + 1;
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < M; ++i) {
    seen += bins[i];
    if (seen >= rank) return static_cast<int>(i);
  }
  return static_cast<int>(M) - 1;
}

class LatencyHistogram {
 public:
  static constexpr int kMaxUs = 20000;

  void add(double us) {
    if (!(us >= 0.0)) us = 0.0;  // also maps NaN to 0
    const auto bin = us >= kMaxUs ? kMaxUs : static_cast<int>(us);
    ++bins_[static_cast<std::size_t>(bin)];
    ++count_;
    if (us > max_us_) max_us_ = us;
  }

  // Upper edge of the bin holding quantile p (0 < p <= 1); the max for the overflow bin.
  double quantile(double p) const {
    if (count_ == 0) return 0.0;
    const int i = quantileBin(bins_, count_, p);
    return i == kMaxUs ? max_us_ : static_cast<double>(i + 1);
  }
  double max() const { return max_us_; }
  std::uint64_t count() const { return count_; }

 private:
  std::array<std::uint32_t, kMaxUs + 1> bins_{};
  std::uint64_t count_ = 0;
  double max_us_ = 0.0;
};

// Counts of a small integer per event (0..N, larger ones in N), e.g. SQP iterations per cycle:
// exact quantiles without storing samples.
template <int N>
class CountHistogram {
 public:
  void add(int k) {
    const int bin = k < 0 ? 0 : (k > N ? N : k);
    ++bins_[static_cast<std::size_t>(bin)];
    ++count_;
  }
  // The smallest k with at least a fraction p of the events at or below it (0 when empty).
  int quantile(double p) const { return count_ == 0 ? 0 : quantileBin(bins_, count_, p); }
  int max() const { return count_ == 0 ? 0 : quantile(1.0); }
  double mean() const {
    double sum = 0.0;
    for (int k = 0; k <= N; ++k) sum += k * static_cast<double>(bins_[static_cast<std::size_t>(k)]);
    return count_ == 0 ? 0.0 : sum / static_cast<double>(count_);
  }
  std::uint64_t count() const { return count_; }

 private:
  std::array<std::uint64_t, N + 1> bins_{};
  std::uint64_t count_ = 0;
};

}  // namespace bimanual::firmware
