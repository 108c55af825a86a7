// The command vocabulary (firmware/loop/commands.hpp) to and from its DDS sample
// (bimanual_msgs Command_): the one conversion, used by the controller's subscriber and by every
// sender (bimanual_teleop, bimanual_console). Field for field; validation is the receiver's.
#pragma once

#include <algorithm>
#include <iterator>

#include "bimanual/firmware/loop/commands.hpp"
#include "bimanual_msgs.h"

namespace bimanual::firmware {

using CommandMsg = bimanual_msgs_msg_dds__Command_;

inline Command fromMsg(const CommandMsg& m) noexcept {
  Command c;
  c.seq = m.seq;
  c.stamp_ns = m.stamp_ns;
  c.kind = m.kind;
  c.mode = m.mode;
  c.hand = m.hand;
  std::copy(std::begin(m.position_W), std::end(m.position_W), c.position_W.begin());
  std::copy(std::begin(m.orientation_W), std::end(m.orientation_W), c.orientation_W.begin());
  return c;
}

inline CommandMsg toMsg(const Command& c) noexcept {
  CommandMsg m{};
  m.seq = c.seq;
  m.stamp_ns = c.stamp_ns;
  m.kind = c.kind;
  m.mode = c.mode;
  m.hand = c.hand;
  std::copy(c.position_W.begin(), c.position_W.end(), std::begin(m.position_W));
  std::copy(c.orientation_W.begin(), c.orientation_W.end(), std::begin(m.orientation_W));
  return m;
}

}  // namespace bimanual::firmware
