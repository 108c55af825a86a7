// The one bounded text writer of the project, for real-time code (event texts, a refused grasp's
// reason): it appends into the caller's char buffer, keeps it NUL-terminated, and truncates
// silently at its size. No allocation, no locale, no C library formatting.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string_view>

namespace bimanual::hal {

class TextWriter {
 public:
  // n >= 1: the buffer's size, the terminating NUL included.
  TextWriter(char* out, std::size_t n) noexcept : out_(out), n_(n) { out_[0] = '\0'; }
  TextWriter& add(std::string_view s) noexcept {
    for (char c : s) {
      if (k_ + 1 >= n_) break;
      out_[k_++] = c;
    }
    out_[k_] = '\0';
    return *this;
  }
  TextWriter& add(unsigned value) noexcept {
    char digits[12];
    int k = 0;
    do {
      digits[k++] = static_cast<char>('0' + value % 10);
      value /= 10;
    } while (value != 0 && k < 12);
    while (k > 0) add(std::string_view(&digits[--k], 1));
    return *this;
  }
  // v >= 0 with two decimals ("0.97"); values above 1e9 are written as 1e9.
  TextWriter& fixed2(double v) noexcept {
    const auto cents = static_cast<unsigned long long>(std::round(std::min(v, 1e9) * 100.0));
    add(static_cast<unsigned>(cents / 100)).add(".");
    if (cents % 100 < 10) add("0");
    return add(static_cast<unsigned>(cents % 100));
  }
  std::size_t size() const noexcept { return k_; }

 private:
  char* out_;
  std::size_t n_, k_ = 0;
};

}  // namespace bimanual::hal
