// Plain C++ telemetry and event records that the real-time thread fills each cycle.
//
// These are what crosses the SPSC rings: fixed-size and trivially copyable, no DDS types, so the
// loop depends only on this header and on the ring. The publisher thread converts them to the
// IDL types (firmware/telemetry/idl/bimanual_msgs.idl) and writes them to DDS.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <type_traits>

#include "bimanual/control/pipeline/mode.hpp"
#include "bimanual/hal/arm.hpp"

namespace bimanual::firmware {

struct ArmTelemetry {
  std::array<double, hal::kArmJoints> q{};
  std::array<double, hal::kArmJoints> dq{};
  std::array<double, hal::kArmJoints> tau_measured{};
  std::array<double, hal::kArmJoints> tau_commanded{};
  std::array<double, hal::kArmJoints> tau_limit{};
  std::uint32_t clamp_mask = 0;    // bit j: joint j clamped this cycle
  std::uint64_t clamps_total = 0;  // clamped joint-commands since start
  // The hand: the operator's command (teleop; else the measured pose) and SEIKO's adapted pose.
  std::array<double, 3> position_hand_commanded_W{};
  std::array<double, 4> orientation_hand_commanded_W{1.0, 0.0, 0.0, 0.0};  // w, x, y, z
  std::array<double, 3> position_hand_adapted_W{};
  std::array<double, 4> orientation_hand_adapted_W{1.0, 0.0, 0.0, 0.0};
};

struct ObjectTelemetry {
  std::array<double, 3> position_commanded_W{};
  std::array<double, 4> orientation_commanded_W{1.0, 0.0, 0.0, 0.0};  // w, x, y, z
  std::array<double, 3> position_adapted_W{};
  std::array<double, 4> orientation_adapted_W{1.0, 0.0, 0.0, 0.0};
  // The object as the arms hold it (left hand pose and the grasp): what the robot measures.
  std::array<double, 3> position_measured_W{};
  std::array<double, 4> orientation_measured_W{1.0, 0.0, 0.0, 0.0};
  // Each device's pose/twist modes now (bits kRotationTwist, kTranslationTwist of commands.hpp).
  std::array<std::uint8_t, 2> command_modes{};
  // [torque; force] applied by each hand, in that hand's contact frame C (z into the object).
  std::array<double, 6> wrench_left_C{};
  std::array<double, 6> wrench_right_C{};
  double friction_mu = 0.0;
};

inline constexpr std::size_t kEventTextSize = 128;

struct SeikoTelemetry {
  double solve_time_us = 0.0;
  std::uint32_t iterations = 0;      // QP (active-set) iterations, all the cycle's QPs
  std::uint32_t sqp_iterations = 0;  // QPs solved this cycle
  std::uint8_t sqp_stop = 0;  // seiko::SqpStop: 0 converged, 1 cap, 2 time budget, 3 failed, 4 soft
  std::uint32_t active_constraints = 0;
  double equilibrium_residual = 0.0;
  std::int32_t status = 0;  // 0 = solved
  std::uint32_t consecutive_failures = 0;
  // In words, while the plan fails in bimanual mode: the limits the held state breaks (SEIKO's
  // elastic check), e.g. "left pad torsion over by 0.12 N*m"; empty otherwise. NUL-terminated.
  std::array<char, kEventTextSize> diagnosis{};
};

// ring_drops and event_drops are filled in by the publisher (it owns the ring counters).
struct LoopTelemetry {
  double cycle_time_us = 0.0;
  double cycle_time_max_us = 0.0;
  double wakeup_latency_us = 0.0;
  std::uint64_t overruns = 0;
  std::uint64_t commands_accepted = 0;
  std::uint64_t commands_rejected = 0;
};

// One cycle's telemetry: what the RT thread pushes into the telemetry ring.
struct TelemetrySample {
  std::uint64_t cycle = 0;
  std::int64_t stamp_ns = 0;  // CLOCK_MONOTONIC at the start of the cycle
  Mode mode = Mode::kBoot;
  std::array<ArmTelemetry, hal::kArmCount> arms{};  // index 0 = left, 1 = right
  ObjectTelemetry object{};
  SeikoTelemetry seiko{};
  LoopTelemetry loop{};
};
static_assert(std::is_trivially_copyable_v<TelemetrySample>);

enum class EventSeverity : std::uint8_t { kInfo = 0, kWarning = 1, kFault = 2 };

// Reason codes of published events (Event_.reason), see telemetry_events.hpp:
//   0            a transition without fault or request (e.g. boot complete)
//   1..99        a fault: the state machine's FaultCode value
//   100 + r      an operator request: 100 + the state machine's Request value (severity warning
//                when the state machine refused it)
inline constexpr std::uint16_t kEventReasonRequestBase = 100;

struct EventSample {
  std::uint64_t cycle = 0;
  std::int64_t stamp_ns = 0;
  Mode from_mode = Mode::kBoot;
  Mode to_mode = Mode::kBoot;
  EventSeverity severity = EventSeverity::kInfo;
  std::uint16_t reason = 0;
  std::uint32_t command_seq = 0;            // the station command this answers (0: none)
  std::array<char, kEventTextSize> text{};  // NUL-terminated
};
static_assert(std::is_trivially_copyable_v<EventSample>);

// Copies at most kEventTextSize-1 characters and terminates; no allocation (RT-safe).
void setEventText(EventSample& event, std::string_view text) noexcept;

}  // namespace bimanual::firmware
