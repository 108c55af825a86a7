// CRC-32C (Castagnoli, reflected polynomial 0x82F63B78, init 0xFFFFFFFF, final xor 0xFFFFFFFF).
// Chosen over CRC-32/IEEE for its larger Hamming distance on short messages (HD 6 up to 5243 bits
// vs HD 4): a 64-byte frame is 512 bits. Table built at compile time; no allocation, no I/O.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace bimanual::hal::can {

namespace detail {
constexpr std::array<std::uint32_t, 256> makeCrc32cTable() noexcept {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) != 0u ? (c >> 1) ^ 0x82F63B78u : c >> 1;
    table[i] = c;
  }
  return table;
}
inline constexpr std::array<std::uint32_t, 256> kCrc32cTable = makeCrc32cTable();
}  // namespace detail

// Continues a CRC over more bytes: pass the previous return value as `state`
// (start with kCrc32cInit, finish with crc32cFinish).
inline constexpr std::uint32_t kCrc32cInit = 0xFFFFFFFFu;
constexpr std::uint32_t crc32cUpdate(std::uint32_t state, const std::uint8_t* data,
                                     std::size_t size) noexcept {
  for (std::size_t i = 0; i < size; ++i)
    state = detail::kCrc32cTable[(state ^ data[i]) & 0xFFu] ^ (state >> 8);
  return state;
}
constexpr std::uint32_t crc32cFinish(std::uint32_t state) noexcept { return state ^ 0xFFFFFFFFu; }
constexpr std::uint32_t crc32c(const std::uint8_t* data, std::size_t size) noexcept {
  return crc32cFinish(crc32cUpdate(kCrc32cInit, data, size));
}

}  // namespace bimanual::hal::can
