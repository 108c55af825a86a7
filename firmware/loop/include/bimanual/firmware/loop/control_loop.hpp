// The real-time loop. One cycle, in this order:
//   read HALs -> state estimation -> operator mapping -> admittance -> SEIKO -> interaction
//   controller -> safety checks -> write HALs -> push telemetry
// (the middle five are pipeline::BimanualController::cycle). After init, a cycle never allocates,
// locks, throws or does I/O: telemetry goes into a preallocated ring that another thread drains,
// and commands come out of one.
#pragma once

#include <array>
#include <cstdint>

#include "bimanual/control/pipeline/controller.hpp"
#include "bimanual/firmware/loop/commands.hpp"
#include "bimanual/firmware/loop/safety.hpp"
#include "bimanual/firmware/loop/spsc_ring.hpp"
#include "bimanual/firmware/loop/state_machine.hpp"
#include "bimanual/firmware/loop/telemetry_rings.hpp"
#include "bimanual/firmware/rt/latency_histogram.hpp"
#include "bimanual/hal/arm.hpp"
#include "bimanual/hal/haptic.hpp"

namespace bimanual::firmware {

struct LoopDevices {
  std::array<hal::ArmInterface*, 2> arms{};
  std::array<hal::HapticInterface*, 2> haptics{};  // may be null (no remote operator)
};

// Where the loop takes operator commands from: any number of SPSC rings (the DDS command
// subscriber's, a scenario's scripted operator station). Validated upstream.
using CommandRing = SpscRing<Command>;

// Running maxima and counters the summary reports; updated every cycle without allocating.
struct LoopStatistics {
  std::uint64_t cycles = 0;
  LatencyHistogram cycle_us, seiko_us;
  double max_torque_ratio = 0.0;
  double max_shoulder_torque_ratio = 0.0;
  double max_configured_torque_ratio = 0.0;  // any joint against its configured limit
  double max_equilibrium_residual = 0.0;
  std::uint64_t seiko_failures = 0;
  CountHistogram<seiko::kMaxSqpIterations> sqp_iterations;  // SEIKO's SQP iterations per cycle
  std::uint64_t seiko_budget_stops = 0;  // cycles whose iterations the time budget cut short
  std::uint64_t seiko_soft_cycles = 0;   // cycles planned by SEIKO's soft fallback (bimanual)
  seiko::GraspVerdict seiko_diagnosis;   // the latest failed or soft plan's conflicting limits
  std::uint64_t commands_applied = 0;
  std::uint64_t telemetry_drops = 0;
  std::uint64_t consecutive_overruns = 0;
  // HAL writes that returned an error. A write fails when the device is faulted or not running
  // or its link is down, which its reads show too (checkSafety: HAL error, stale state).
  std::uint64_t hal_write_failures = 0;
};

class ControlLoop {
 public:
  ControlLoop(const LoopDevices& devices, pipeline::BimanualController& controller,
              const SafetyConfig& safety, double period);

  // Optional sinks and sources (init-time).
  void setTelemetry(TelemetryRings* rings) { telemetry_ = rings; }
  void addCommandSource(CommandRing* ring);

  // Init phase: the devices must be started. Reads the first states and sets the controller's
  // desired state to the measured one. Throws std::runtime_error ("boot: <reason>") when an arm
  // gives no valid first state or the controller refuses it.
  void boot();

  // One cycle. `overrun` tells the loop that the previous cycle missed its deadline.
  void cycle(double time, bool overrun) noexcept;

  const StateMachine& stateMachine() const { return sm_; }
  const LoopStatistics& statistics() const { return stats_; }
  const pipeline::ControllerOutputs& outputs() const { return out_; }
  const pipeline::ControllerInputs& inputs() const { return in_; }
  const pipeline::BimanualController& controller() const { return controller_; }
  // Joint 2, the paper's torque-limited joint (index into an arm's joints).
  static constexpr int kShoulder = 1;
  // The configured torque limit of an arm's shoulder (joint 2, the paper's limited joint), N*m:
  // SEIKO's torque_limit_ratio times the actuator limit.
  double shoulderLimit(int arm) const noexcept;
  // This cycle's telemetry record (what pushTelemetry publishes).
  void fillTelemetry(TelemetrySample& sample) const noexcept;
  // Injects a request as if an operator command had arrived (tests, scripted stations).
  void request(Request request) noexcept {
    pending_request_ = request;
    pending_seq_ = 0;
  }

 private:
  void readHals() noexcept;
  void applyCommands() noexcept;
  void runController() noexcept;
  void checkSafety(bool overrun) noexcept;
  void writeHals() noexcept;
  void pushTelemetry() noexcept;
  void changeMode(Request request) noexcept;
  void noteController(pipeline::Status status) noexcept;  // keeps the first refusal
  void accumulate() noexcept;

  LoopDevices devices_;
  pipeline::BimanualController& controller_;
  SafetyConfig safety_;
  double period_;
  StateMachine sm_;
  TelemetryRings* telemetry_ = nullptr;
  std::array<CommandRing*, 4> command_sources_{};
  int num_command_sources_ = 0;
  Request pending_request_ = Request::kNone;
  std::uint32_t pending_seq_ = 0;  // the station command of pending_request_ (0: a local request)
  // The first update the controller refused this cycle (commands, mode changes, its cycle);
  // checkSafety faults on it.
  pipeline::Status controller_status_ = pipeline::Status::kOk;

  pipeline::ControllerInputs in_;
  pipeline::ControllerOutputs out_;
  std::array<hal::Status, 2> arm_status_, haptic_status_;
  std::array<FreshnessTracker, 2> arm_fresh_, haptic_fresh_;
  std::array<hal::ArmState, 2> last_valid_arm_;
  std::array<hal::JointVector, 2> hold_ff_;
  SafetyVerdict verdict_;
  LoopStatistics stats_;
  std::uint64_t events_published_ = 0;
  double time_ = 0.0;
  std::int64_t cycle_start_ns_ = 0;
};

}  // namespace bimanual::firmware
