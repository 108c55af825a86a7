// The controller's operating modes and their transitions, with latched faults and an event log.
//
//   boot -> idle -> teleop (independent) -> bimanual -> release -> teleop | idle | bimanual
//   any  -> fault (latched) -> idle only on an explicit reset
//
// idle holds the arms (gravity compensation + joint hold); teleop (independent mode) maps each
// haptic device to one hand; bimanual means the grasp is established and SEIKO acts on the object;
// release ramps the contact wrenches down before the hands may move apart. Every transition,
// accepted or refused, is recorded as an Event in a fixed ring (oldest overwritten, overwrites
// counted).
#pragma once

#include <array>
#include <cstdint>

#include "bimanual/control/seiko/grasp_check.hpp"
#include "bimanual/firmware/loop/telemetry_types.hpp"  // Mode: one enum for the loop and its telemetry

namespace bimanual::firmware {

enum class FaultCode : std::uint8_t {
  kNone = 0,
  kStaleArmState,     // no fresh arm state within the allowed cycles
  kStaleHapticState,  // no fresh haptic state within the allowed cycles
  kHalError,          // a backend reported an error (bus-off, lost frames, ...)
  kNonFinite,         // NaN/Inf in a measured state or a computed command
  kJointLimit,        // measured joint position/velocity beyond its hard limit
  kTorqueLimit,       // a computed torque beyond its limit before clamping, repeatedly
  kSeikoFailure,      // too many consecutive SEIKO solve failures
  kMissedDeadlines,   // too many consecutive loop overruns
  kObjectLost,        // the grasp was lost (object slipped or fell)
  kRejectedUpdate,    // the controller refused a state, target or grasp (detail: pipeline::Status)
};

enum class Request : std::uint8_t { kNone, kIdle, kTeleop, kBimanual, kRelease, kReset };

inline const char* toString(Mode mode) { return modeName(mode); }
const char* toString(FaultCode code);
const char* toString(Request request);

struct Event {
  std::uint64_t cycle = 0;
  Mode from = Mode::kBoot;
  Mode to = Mode::kBoot;
  FaultCode fault = FaultCode::kNone;
  Request request = Request::kNone;
  bool accepted = true;
  std::uint16_t fault_detail = 0;  // e.g. the joint index or arm index
  seiko::GraspVerdict grasp{};     // a bimanual request refused: the limit the grasp breaks
  std::uint32_t command_seq = 0;   // the station command that made the request (0: none)
};

// The transitions of the picture above: whether `request` may leave mode `from`.
bool transitionAllowed(Mode from, Request request);

class StateMachine {
 public:
  static constexpr std::size_t kEventCapacity = 256;

  Mode mode() const { return mode_; }
  FaultCode latchedFault() const { return fault_; }
  bool faulted() const { return mode_ == Mode::kFault; }

  // Boot finished: the first valid states have been read.
  void bootComplete(std::uint64_t cycle);
  // An operator request; returns false (and logs a refused event) if not allowed from this mode.
  // command_seq: the station command it came from, carried by the event (its verdict).
  bool request(Request request, std::uint64_t cycle, std::uint32_t command_seq = 0);
  // Whether `request` is allowed from the current mode (request() would accept it).
  bool allowed(Request request) const;
  // Refuses an allowed request for a reason of the controller's (a grasp it cannot hold): the
  // mode stays, a refused event carries the reason.
  void refuse(Request request, const seiko::GraspVerdict& grasp, std::uint64_t cycle,
              std::uint32_t command_seq = 0);
  // Enters fault (latched). The first fault is kept; later ones while faulted are only counted.
  void fault(FaultCode code, std::uint16_t detail, std::uint64_t cycle);

  // Event log access: events are numbered from 0; [firstEvent(), eventCount()) are available.
  std::uint64_t eventCount() const { return event_count_; }
  std::uint64_t firstEvent() const {
    return event_count_ > kEventCapacity ? event_count_ - kEventCapacity : 0;
  }
  const Event& event(std::uint64_t index) const { return events_[index % kEventCapacity]; }
  std::uint64_t faultsWhileFaulted() const { return faults_while_faulted_; }

 private:
  void log(const Event& event);

  Mode mode_ = Mode::kBoot;
  FaultCode fault_ = FaultCode::kNone;
  std::array<Event, kEventCapacity> events_{};
  std::uint64_t event_count_ = 0;
  std::uint64_t faults_while_faulted_ = 0;
};

}  // namespace bimanual::firmware
