#include "bimanual/firmware/report/run_summary.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace bimanual::firmware {
namespace {

nlohmann::json stats(const TimeStats& s) {
  return {{"p50", s.p50}, {"p99", s.p99}, {"max", s.max}};
}

}  // namespace

std::string toJson(const RunSummary& s) {
  nlohmann::json j;
  j["scenario"] = s.scenario;
  j["backend"] = s.backend;
  j["seiko_enabled"] = s.seiko_enabled;
  j["seed"] = s.seed;
  j["cycles"] = s.cycles;
  j["duration_s"] = s.duration_s;
  j["object_observed"] = s.object_observed;
  j["object_dropped"] = s.object_dropped;
  j["torque_limit_ratio"] = s.torque_limit_ratio;
  j["max_torque_ratio"] = s.max_torque_ratio;
  j["max_shoulder_torque_ratio"] = s.max_shoulder_torque_ratio;
  j["max_configured_torque_ratio"] = s.max_configured_torque_ratio;
  j["max_friction_ratio"] = s.max_friction_ratio;
  j["max_equilibrium_residual"] = s.max_equilibrium_residual;
  j["initial_object_position"] = s.initial_object_position;
  j["final_object_position"] = s.final_object_position;
  j["final_object_target_position"] = s.final_object_target_position;
  j["final_object_adapted_position"] = s.final_object_adapted_position;
  j["final_object_rpy"] = s.final_object_rpy;
  j["final_object_target_rpy"] = s.final_object_target_rpy;
  j["final_object_adapted_rpy"] = s.final_object_adapted_rpy;
  j["max_object_slip"] = s.max_object_slip;
  j["max_pad_normal_force"] = s.max_pad_normal_force;
  j["pad_normal_force_limit"] = s.pad_normal_force_limit;
  if (s.goal_enabled) {
    j["goal"] = {{"position", s.goal_position},
                 {"tolerance", s.goal_tolerance},
                 {"final_offset", s.final_goal_offset},
                 {"final_error", s.final_goal_error},
                 {"reached", s.final_goal_error <= s.goal_tolerance}};
  } else {
    j["goal"] = nullptr;
  }
  j["final_object_rotation"] = s.final_object_rotation;
  j["final_object_target_rotation"] = s.final_object_target_rotation;
  j["final_object_adapted_rotation"] = s.final_object_adapted_rotation;
  j["shoulder_bind_time_s"] = s.shoulder_bind_time_s;
  j["target_rotation_at_bind"] = s.target_rotation_at_bind;
  j["adapted_rotation_at_bind"] = s.adapted_rotation_at_bind;
  j["max_adaptation_angle_before_bind"] = s.max_adaptation_angle_before_bind;
  j["max_adaptation_angle"] = s.max_adaptation_angle;
  j["max_adaptation_distance"] = s.max_adaptation_distance;
  j["max_adaptation_offset"] = s.max_adaptation_offset;
  j["allocations_after_init"] = s.allocations_after_init;
  j["overruns"] = s.overruns;
  j["torque_clamps"] = s.torque_clamps;
  j["rate_clamps"] = s.rate_clamps;
  j["seiko_failures"] = s.seiko_failures;
  j["cycle_time_us"] = stats(s.cycle_time_us);
  j["seiko_time_us"] = stats(s.seiko_time_us);
  j["sqp_iterations"] = stats(s.sqp_iterations);
  j["sqp_iterations_mean"] = s.sqp_iterations_mean;
  j["seiko_budget_stops"] = s.seiko_budget_stops;
  j["seiko_soft_cycles"] = s.seiko_soft_cycles;
  j["seiko_diagnosis"] = s.seiko_diagnosis;
  j["final_mode"] = s.final_mode;
  j["faults"] = s.faults;
  j["events"] = s.events;
  j["refused_grasps"] = s.refused_grasps;
  j["warnings"] = s.warnings;
  if (!s.object_observed) {
    for (const char* k : {"object_dropped", "max_friction_ratio", "initial_object_position",
                          "final_object_position", "final_object_rpy", "final_object_rotation",
                          "max_object_slip", "max_pad_normal_force"}) {
      j[k] = nullptr;
    }
  }
  if (!s.can_links.empty()) {
    nlohmann::json links = nlohmann::json::array();
    for (const CanLinkSummary& c : s.can_links) {
      links.push_back({{"device", c.device},
                       {"interface", c.interface},
                       {"node", c.node},
                       {"commands_sent", c.commands_sent},
                       {"states_received", c.states_received},
                       {"frames_accepted", c.frames_accepted},
                       {"lost", c.lost},
                       {"late", c.late},
                       {"corrupt", c.corrupt},
                       {"duplicates", c.duplicates},
                       {"out_of_order", c.out_of_order},
                       {"error_frames", c.error_frames},
                       {"bus_off", c.bus_off},
                       {"faults_latched", c.faults_latched},
                       {"tx_failures", c.tx_failures},
                       {"fault_reason", c.fault_reason}});
    }
    j["can"] = links;
  }
  return j.dump(2) + "\n";
}

void printHumanSummary(const RunSummary& s, std::FILE* out) {
  const auto& p = s.final_object_position;
  const auto& t = s.final_object_target_position;
  const auto& a = s.final_object_adapted_position;
  std::fprintf(out, "scenario %s (%s backend, SEIKO %s, seed %llu): %llu cycles, %.3f s\n",
               s.scenario.c_str(), s.backend.c_str(), s.seiko_enabled ? "on" : "off",
               static_cast<unsigned long long>(s.seed), static_cast<unsigned long long>(s.cycles),
               s.duration_s);
  if (s.object_observed) {
    std::fprintf(
        out, "  object: %s, final position (%.3f, %.3f, %.3f) m, max slip in the hand %.1f mm\n",
        s.object_dropped ? "DROPPED" : "held", p[0], p[1], p[2], 1e3 * s.max_object_slip);
  } else {
    std::fprintf(out, "  object: not observable from this backend (the plant reports it)\n");
  }
  if (s.goal_enabled) {
    const auto& g = s.goal_position;
    std::fprintf(out, "  goal (%.3f, %.3f, %.3f) m: final error %.1f mm (tolerance %.1f mm) %s\n",
                 g[0], g[1], g[2], 1e3 * s.final_goal_error, 1e3 * s.goal_tolerance,
                 s.final_goal_error <= s.goal_tolerance ? "reached" : "MISSED");
  }
  std::fprintf(out, "  operator target (%.3f, %.3f, %.3f) m, SEIKO adapted (%.3f, %.3f, %.3f) m\n",
               t[0], t[1], t[2], a[0], a[1], a[2]);
  std::fprintf(out,
               "  max |tau|/limit %.3f (vs the configured limits %.3f, the shoulder's %.3f), max "
               "friction use %.3f, max equilibrium residual %.2e\n",
               s.max_torque_ratio, s.max_configured_torque_ratio, s.max_shoulder_torque_ratio,
               s.max_friction_ratio, s.max_equilibrium_residual);
  const auto& r = s.final_object_rotation;
  const auto& rt = s.final_object_target_rotation;
  const auto& ra = s.final_object_adapted_rotation;
  if (s.object_observed) {
    std::fprintf(out, "  rotation (rad, W): object (%.3f, %.3f, %.3f),", r[0], r[1], r[2]);
  } else {
    std::fprintf(out, "  rotation (rad, W):");
  }
  std::fprintf(out, " target (%.3f, %.3f, %.3f), adapted (%.3f, %.3f, %.3f)\n", rt[0], rt[1], rt[2],
               ra[0], ra[1], ra[2]);
  std::fprintf(out,
               "  shoulder limit bound at t=%.3f s; max command-adapted gap %.3f rad (%.3f before "
               "binding), %.1f mm\n",
               s.shoulder_bind_time_s, s.max_adaptation_angle, s.max_adaptation_angle_before_bind,
               1e3 * s.max_adaptation_distance);
  std::fprintf(
      out,
      "  cycle time p50/p99/max %.1f/%.1f/%.1f us, SEIKO %.1f/%.1f/%.1f us, overruns %llu, "
      "allocations after init %llu\n",
      s.cycle_time_us.p50, s.cycle_time_us.p99, s.cycle_time_us.max, s.seiko_time_us.p50,
      s.seiko_time_us.p99, s.seiko_time_us.max, static_cast<unsigned long long>(s.overruns),
      static_cast<unsigned long long>(s.allocations_after_init));
  std::fprintf(out,
               "  SEIKO's SQP iterations per cycle p50/p99/max %.0f/%.0f/%.0f (mean %.2f), cut by "
               "the time budget %llu times\n",
               s.sqp_iterations.p50, s.sqp_iterations.p99, s.sqp_iterations.max,
               s.sqp_iterations_mean, static_cast<unsigned long long>(s.seiko_budget_stops));
  if (s.seiko_soft_cycles > 0) {
    std::fprintf(out, "  SEIKO's soft fallback kept the object held for %llu cycles\n",
                 static_cast<unsigned long long>(s.seiko_soft_cycles));
  }
  if (!s.seiko_diagnosis.empty()) {
    std::fprintf(out, "  SEIKO's plan was infeasible while holding: %s\n",
                 s.seiko_diagnosis.c_str());
  }
  std::fprintf(out, "  final mode %s, faults: %s\n", s.final_mode.c_str(),
               s.faults.empty() ? "none" : "");
  for (const auto& f : s.faults) std::fprintf(out, "    %s\n", f.c_str());
  for (const auto& refusal : s.refused_grasps) {
    std::fprintf(out, "  bimanual refused, the grasp cannot be held: %s\n", refusal.c_str());
  }
  for (const CanLinkSummary& c : s.can_links) {
    std::fprintf(out,
                 "  can %s (%s node %u): %llu commands, %llu states, lost %llu, late %llu, "
                 "corrupt %llu, dup/ooo %llu/%llu, faults %llu%s%s\n",
                 c.device.c_str(), c.interface.c_str(), c.node,
                 static_cast<unsigned long long>(c.commands_sent),
                 static_cast<unsigned long long>(c.states_received),
                 static_cast<unsigned long long>(c.lost), static_cast<unsigned long long>(c.late),
                 static_cast<unsigned long long>(c.corrupt),
                 static_cast<unsigned long long>(c.duplicates),
                 static_cast<unsigned long long>(c.out_of_order),
                 static_cast<unsigned long long>(c.faults_latched),
                 c.fault_reason.empty() ? "" : ": ", c.fault_reason.c_str());
  }
}

void writeJson(const RunSummary& summary, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write the summary");
  out << toJson(summary);
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace bimanual::firmware
