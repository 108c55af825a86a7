// What a run reports at its end (`bimanual_fw --summary OUT.json`). Filled by the loop from
// preallocated accumulators; converted to JSON once, after the real-time phase.
#pragma once

#include <array>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "bimanual/hal/arm.hpp"

namespace bimanual::firmware {

struct TimeStats {
  double p50 = 0.0, p99 = 0.0, max = 0.0;  // µs
};

// One CAN link's counters (--backend can), from hal::can::CanLinkCounters.
struct CanLinkSummary {
  std::string device, interface;
  unsigned node = 0;
  std::uint64_t commands_sent = 0;
  std::uint64_t states_received = 0;  // complete state samples (arm: 2 frames each)
  std::uint64_t frames_accepted = 0;  // valid, in-order state frames
  std::uint64_t lost = 0;             // state samples skipped (sequence gaps)
  std::uint64_t late = 0;             // reads without a fresh sample (answer not there yet)
  std::uint64_t corrupt = 0;          // frames rejected by the codec (CRC, length, range, ...)
  std::uint64_t duplicates = 0, out_of_order = 0;
  std::uint64_t error_frames = 0, bus_off = 0, faults_latched = 0, tx_failures = 0;
  std::string fault_reason;
};

struct RunSummary {
  std::string scenario;
  std::string backend;
  bool seiko_enabled = true;
  std::uint64_t seed = 0;
  std::uint64_t cycles = 0;
  double duration_s = 0.0;  // simulated (fast) or wall-clock time covered by the cycles

  bool object_dropped = false;
  // The configured torque limits SEIKO plans within, as fractions of the actuator limits (left
  // joints 1-7, then right).
  std::array<double, hal::kArmCount * hal::kArmJoints> torque_limit_ratio{};
  double max_torque_ratio = 0.0;  // max over time, arms, joints of |tau_commanded| / tau_limit
  double max_shoulder_torque_ratio = 0.0;    // the same for joint 2 against its *configured* limit
  double max_configured_torque_ratio = 0.0;  // any joint against its configured limit
  double max_friction_ratio = 0.0;  // max over time and hands of |f_tangential| / (mu f_normal)
  double max_equilibrium_residual = 0.0;  // SEIKO's, N or N*m
  std::array<double, 3> initial_object_position{};
  std::array<double, 3> final_object_position{};          // simulated (measured) object, W
  std::array<double, 3> final_object_target_position{};   // the operator's command, W
  std::array<double, 3> final_object_adapted_position{};  // SEIKO's adapted target, W
  std::array<double, 3> final_object_rpy{};               // rad, W
  std::array<double, 3> final_object_target_rpy{};
  std::array<double, 3> final_object_adapted_rpy{};
  double max_object_slip = 0.0;  // m, max displacement of the object relative to the left hand
  // The pads' real contact normal forces (N, max over time and pads) and SEIKO's bound f_max.
  double max_pad_normal_force = 0.0;
  double pad_normal_force_limit = 0.0;
  // The scenario's goal for the object's geometric centre (W) and the final error (m).
  bool goal_enabled = false;
  std::array<double, 3> goal_position{};
  double goal_tolerance = 0.0;
  std::array<double, 3> final_goal_offset{};  // final centre - goal, W
  double final_goal_error = 0.0;
  // Rotation vectors (rad, W axes) of the object since the run's start (simulated truth) and of
  // the commanded and adapted object poses since the switch to bimanual mode.
  std::array<double, 3> final_object_rotation{};
  std::array<double, 3> final_object_target_rotation{};
  std::array<double, 3> final_object_adapted_rotation{};
  // Where a shoulder first delivered >= 0.99 of its configured limit in bimanual mode (-1: never),
  // and the commanded and adapted rotations then: the paper's torque-limit experiments (§IV).
  double shoulder_bind_time_s = -1.0;
  std::array<double, 3> target_rotation_at_bind{};
  std::array<double, 3> adapted_rotation_at_bind{};
  // Max over time of the angle and distance between the commanded and the adapted object pose,
  // before the shoulder bound and over the whole run (rad, m).
  double max_adaptation_angle_before_bind = 0.0;
  double max_adaptation_angle = 0.0;
  double max_adaptation_distance = 0.0;
  std::array<double, 3> max_adaptation_offset{};  // m, max |adapted - commanded| per W axis
  // False when this process cannot see the object (--backend can: the plant on the far side of
  // the bus reports it); the object fields are then written as null.
  bool object_observed = true;

  std::uint64_t allocations_after_init = 0;  // counted on the loop thread by the probe
  std::uint64_t overruns = 0;
  std::uint64_t torque_clamps = 0;
  std::uint64_t rate_clamps = 0;
  std::uint64_t seiko_failures = 0;
  TimeStats cycle_time_us, seiko_time_us;
  // SEIKO's SQP iterations per cycle (p50, p99, max; the mean), the cycles the time budget cut
  // short, and, if its plan failed while holding, the limits that conflicted then, in words.
  TimeStats sqp_iterations;
  double sqp_iterations_mean = 0.0;
  std::uint64_t seiko_budget_stops = 0;
  std::uint64_t seiko_soft_cycles =
      0;  // cycles the soft fallback planned (limits that may give gave)
  std::string seiko_diagnosis;
  std::string final_mode;
  std::vector<std::string> faults;  // fault reasons, in order
  std::vector<std::string> events;  // "t=1.234 idle->teleop" ...
  // Bimanual requests refused because SEIKO cannot hold the grasp: the limit each one breaks.
  std::vector<std::string> refused_grasps;
  std::vector<std::string> warnings;
  std::vector<CanLinkSummary> can_links;  // --backend can only ("can" in the JSON)
};

// Pretty-printed JSON (2-space indent). Init/shutdown only.
std::string toJson(const RunSummary& summary);
// A few lines for a person: outcome, limits, timing, faults.
void printHumanSummary(const RunSummary& summary, std::FILE* out);
// Throws std::runtime_error with the path on failure.
void writeJson(const RunSummary& summary, const std::string& path);

}  // namespace bimanual::firmware
