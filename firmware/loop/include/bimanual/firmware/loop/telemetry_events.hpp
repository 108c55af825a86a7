// Converts a state-machine Event into the published EventSample. Header-only and allocation-free:
// the loop (control_loop.cpp) calls it when it pushes an event into its TelemetryRings.
#pragma once

#include <array>
#include <cstdint>

#include "bimanual/firmware/loop/state_machine.hpp"
#include "bimanual/firmware/loop/telemetry_types.hpp"
#include "bimanual/hal/text.hpp"

namespace bimanual::firmware {

// "not allowed in bimanual (from there: release)": why the state machine refused a request.
inline void addNotAllowed(hal::TextWriter& text, Mode from) noexcept {
  text.add(": not allowed in ").add(modeName(from)).add(" (from there:");
  const char* sep = " ";
  for (const Request r :
       {Request::kIdle, Request::kTeleop, Request::kBimanual, Request::kRelease, Request::kReset}) {
    if (!transitionAllowed(from, r)) continue;
    text.add(sep).add(toString(r));
    sep = ", ";
  }
  if (*sep == ' ') text.add(" nothing");
  text.add(")");
}

// Text such as "fault torque_limit detail 3", "request bimanual refused" or "boot -> idle".
// No allocation: the RT thread may call it before pushEvent().
inline EventSample toEventSample(const Event& event, std::int64_t stamp_ns) noexcept {
  EventSample s;
  s.cycle = event.cycle;
  s.stamp_ns = stamp_ns;
  s.from_mode = event.from;
  s.to_mode = event.to;
  s.command_seq = event.command_seq;
  s.text.fill('\0');
  hal::TextWriter text(s.text.data(), s.text.size());
  if (event.fault != FaultCode::kNone) {
    s.severity = EventSeverity::kFault;
    s.reason = static_cast<std::uint16_t>(event.fault);
    text.add("fault ").add(toString(event.fault)).add(" detail ").add(event.fault_detail);
  } else if (event.request != Request::kNone) {
    s.severity = event.accepted ? EventSeverity::kInfo : EventSeverity::kWarning;
    s.reason = static_cast<std::uint16_t>(kEventReasonRequestBase +
                                          static_cast<std::uint16_t>(event.request));
    text.add("request ")
        .add(toString(event.request))
        .add(event.accepted ? " accepted" : " refused");
    if (!event.accepted && !event.grasp.holdable()) {
      char why[kEventTextSize];
      seiko::describe(event.grasp, why, sizeof why);
      text.add(": ").add(why);
    } else if (!event.accepted) {
      addNotAllowed(text, event.from);
    }
  } else {
    s.severity = EventSeverity::kInfo;
    s.reason = 0;
    text.add(modeName(event.from)).add(" -> ").add(modeName(event.to));
  }
  return s;
}

}  // namespace bimanual::firmware
