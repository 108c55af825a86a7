#include "bimanual/firmware/run_summary.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace bimanual::firmware {
namespace {

nlohmann::json stats(const TimeStats& s) { return {{"p50", s.p50}, {"p99", s.p99}, {"max", s.max}}; }

}  // namespace

std::string toJson(const RunSummary& s) {
  nlohmann::json j;
  j["scenario"] = s.scenario;
  j["backend"] = s.backend;
  j["seiko_enabled"] = s.seiko_enabled;
  j["seed"] = s.seed;
  j["cycles"] = s.cycles;
  j["duration_s"] = s.duration_s;
  j["object_dropped"] = s.object_dropped;
  j["max_torque_ratio"] = s.max_torque_ratio;
  j["max_shoulder_torque_ratio"] = s.max_shoulder_torque_ratio;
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
  j["allocations_after_init"] = s.allocations_after_init;
  j["overruns"] = s.overruns;
  j["torque_clamps"] = s.torque_clamps;
  j["rate_clamps"] = s.rate_clamps;
  j["seiko_failures"] = s.seiko_failures;
  j["cycle_time_us"] = stats(s.cycle_time_us);
  j["seiko_time_us"] = stats(s.seiko_time_us);
  j["final_mode"] = s.final_mode;
  j["faults"] = s.faults;
  j["events"] = s.events;
  j["warnings"] = s.warnings;
  return j.dump(2) + "\n";
}

void writeJson(const RunSummary& summary, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write the summary");
  out << toJson(summary);
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace bimanual::firmware
