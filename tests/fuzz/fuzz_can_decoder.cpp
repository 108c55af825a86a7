// libFuzzer target for one frame decoder (chosen at compile time with -DBIMANUAL_FUZZ_DOOR=1..5:
// arm command, arm state kinematics, arm state dynamics, haptic command, haptic state).
// Input: byte 0 = control (bit 0: reseal the CRC so the fuzzer reaches the field checks;
// bit 1: take the identifier from byte 2..3 instead of the expected one; bit 2: classic frame;
// bit 3: random node from byte 4), byte 1 = length, the rest = payload.
// Properties: the decoder never crashes; a rejected frame leaves the output untouched; an
// accepted frame re-encodes to exactly the same 64 bytes (the codec is a bijection on valid
// frames).
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "bimanual/hal/can/codec/protocol.hpp"

namespace can = bimanual::hal::can;

namespace {

#if BIMANUAL_FUZZ_DOOR == 1
using Msg = can::ArmCommandMsg;
std::uint32_t expectedId(std::uint8_t n) { return can::armCommandId(n); }
#elif BIMANUAL_FUZZ_DOOR == 2
using Msg = can::ArmStateKinematicsMsg;
std::uint32_t expectedId(std::uint8_t n) { return can::armStateKinematicsId(n); }
#elif BIMANUAL_FUZZ_DOOR == 3
using Msg = can::ArmStateDynamicsMsg;
std::uint32_t expectedId(std::uint8_t n) { return can::armStateDynamicsId(n); }
#elif BIMANUAL_FUZZ_DOOR == 4
using Msg = can::HapticCommandMsg;
std::uint32_t expectedId(std::uint8_t n) { return can::hapticCommandId(n); }
#elif BIMANUAL_FUZZ_DOOR == 5
using Msg = can::HapticStateMsg;
std::uint32_t expectedId(std::uint8_t n) { return can::hapticStateId(n); }
#else
#error "BIMANUAL_FUZZ_DOOR must be 1..5"
#endif

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const std::uint8_t ctl = data[0];
  can::CanFrame f;
  std::uint8_t node = 1;
  if ((ctl & 8) != 0 && size > 4) node = data[4] & 0x1F;  // may exceed 15 on purpose
  f.id = expectedId(node & 0x0F);
  if ((ctl & 2) != 0 && size > 3)
    f.id = (static_cast<std::uint32_t>(data[2]) << 8 | data[3]) & 0x7FF;
  f.flags = (ctl & 4) != 0 ? 0 : (can::kFlagFd | can::kFlagBrs);
  if ((ctl & 16) != 0) f.flags = static_cast<std::uint8_t>(f.flags | (ctl >> 5));  // odd flags
  f.len = data[1] > 64 ? 64 : data[1];
  const std::size_t n = size - 2 < 64 ? size - 2 : 64;
  std::memcpy(f.data.data(), data + 2, n);
  if ((ctl & 1) != 0) can::sealFrame(f);

  Msg out;
  out.sequence = 0xBEEF;
  const can::CodecStatus s = can::decode(f, node, out);
  if (s != can::CodecStatus::kOk) {
    if (out.sequence != 0xBEEF) __builtin_trap();  // rejected frame touched the output
    return 0;
  }
  can::CanFrame again;
  if (can::encode(out, node, again) != can::CodecStatus::kOk) __builtin_trap();
  if (again.id != f.id || again.len != 64 || std::memcmp(again.data.data(), f.data.data(), 64) != 0)
    __builtin_trap();  // decode/encode not inverse on an accepted frame
  return 0;
}
