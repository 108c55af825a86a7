#include "bimanual/firmware/loop/state_machine.hpp"

namespace bimanual::firmware {

const char* toString(FaultCode code) {
  switch (code) {
    case FaultCode::kNone:
      return "none";
    case FaultCode::kStaleArmState:
      return "stale_arm_state";
    case FaultCode::kStaleHapticState:
      return "stale_haptic_state";
    case FaultCode::kHalError:
      return "hal_error";
    case FaultCode::kNonFinite:
      return "non_finite";
    case FaultCode::kJointLimit:
      return "joint_limit";
    case FaultCode::kTorqueLimit:
      return "torque_limit";
    case FaultCode::kSeikoFailure:
      return "seiko_failure";
    case FaultCode::kMissedDeadlines:
      return "missed_deadlines";
    case FaultCode::kObjectLost:
      return "object_lost";
    case FaultCode::kRejectedUpdate:
      return "rejected_update";
  }
  return "unknown";
}

const char* toString(Request request) {
  switch (request) {
    case Request::kNone:
      return "none";
    case Request::kIdle:
      return "idle";
    case Request::kTeleop:
      return "teleop";
    case Request::kBimanual:
      return "bimanual";
    case Request::kRelease:
      return "release";
    case Request::kReset:
      return "reset";
  }
  return "unknown";
}

namespace {
Mode target(Request request) {
  switch (request) {
    case Request::kIdle:
      return Mode::kIdle;
    case Request::kTeleop:
      return Mode::kTeleop;
    case Request::kBimanual:
      return Mode::kBimanual;
    case Request::kRelease:
      return Mode::kRelease;
    case Request::kReset:
      return Mode::kIdle;
    case Request::kNone:
      break;
  }
  return Mode::kBoot;
}
}  // namespace

void StateMachine::bootComplete(std::uint64_t cycle) {
  if (mode_ != Mode::kBoot) return;
  log(Event{cycle, mode_, Mode::kIdle, FaultCode::kNone, Request::kNone, true, 0});
  mode_ = Mode::kIdle;
}

// Holding an object, the only way out of bimanual is through release (dropping the wrenches at
// once would drop the object); a fault is left only by reset.
bool transitionAllowed(Mode from, Request request) {
  switch (from) {
    case Mode::kBoot:
      return false;
    case Mode::kFault:
      return request == Request::kReset;
    case Mode::kIdle:
      return request == Request::kTeleop;
    case Mode::kTeleop:
      return request == Request::kIdle || request == Request::kBimanual;
    case Mode::kBimanual:
      return request == Request::kRelease;
    case Mode::kRelease:
      return request == Request::kTeleop || request == Request::kIdle ||
             request == Request::kBimanual;
  }
  return false;
}

bool StateMachine::allowed(Request request) const { return transitionAllowed(mode_, request); }

bool StateMachine::request(Request request, std::uint64_t cycle, std::uint32_t command_seq) {
  if (request == Request::kNone) return true;
  const bool ok = allowed(request);
  const Mode to = ok ? target(request) : mode_;
  Event e{cycle, mode_, to, FaultCode::kNone, request, ok, 0};
  e.command_seq = command_seq;
  log(e);
  if (ok) {
    if (mode_ == Mode::kFault) fault_ = FaultCode::kNone;
    mode_ = to;
  }
  return ok;
}

void StateMachine::refuse(Request request, const seiko::GraspVerdict& grasp, std::uint64_t cycle,
                          std::uint32_t command_seq) {
  Event e{cycle, mode_, mode_, FaultCode::kNone, request, false, 0};
  e.grasp = grasp;
  e.command_seq = command_seq;
  log(e);
}

void StateMachine::fault(FaultCode code, std::uint16_t detail, std::uint64_t cycle) {
  if (mode_ == Mode::kFault) {
    ++faults_while_faulted_;
    return;
  }
  log(Event{cycle, mode_, Mode::kFault, code, Request::kNone, true, detail});
  fault_ = code;
  mode_ = Mode::kFault;
}

void StateMachine::log(const Event& event) {
  events_[event_count_ % kEventCapacity] = event;
  ++event_count_;
}

}  // namespace bimanual::firmware
