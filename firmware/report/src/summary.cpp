#include "bimanual/firmware/report/summary.hpp"

#include <cstdio>
#include <utility>

#include "bimanual/control/math/lie.hpp"

namespace bimanual::firmware {
namespace {

std::array<double, 3> arr(const Vector3& v) { return {v.x(), v.y(), v.z()}; }

// The limits a grasp verdict names, in words; empty when the grasp can be held.
std::string inWords(const seiko::GraspVerdict& verdict) {
  if (verdict.holdable()) return {};
  char why[kEventTextSize];
  seiko::describe(verdict, why, sizeof why);
  return why;
}

std::array<double, 3> rpy(const Matrix3& R) {
  const Vector3 e = R.eulerAngles(2, 1, 0);  // yaw, pitch, roll
  return {e(2), e(1), e(0)};
}

void addLimits(const ControlLoop& loop, RunSummary& s) {
  const auto& ratio = loop.controller().seikoSolver().config().torque_limit_ratio;
  for (std::size_t j = 0; j < s.torque_limit_ratio.size(); ++j) {
    s.torque_limit_ratio[j] = ratio(static_cast<Eigen::Index>(j));
  }
  const LoopStatistics& st = loop.statistics();
  s.max_torque_ratio = st.max_torque_ratio;
  s.max_shoulder_torque_ratio = st.max_shoulder_torque_ratio;
  s.max_configured_torque_ratio = st.max_configured_torque_ratio;
  s.max_equilibrium_residual = st.max_equilibrium_residual;
}

void addObject(const RunFacts& f, const ControlLoop& loop, const MotionWatch& motion,
               RunSummary& s) {
  const pipeline::ControllerOutputs& out = loop.outputs();
  s.object_observed = f.object_final.has_value();
  s.object_dropped = f.object.dropped;
  s.max_friction_ratio = f.object.max_friction_ratio;
  s.initial_object_position = arr(f.object.start);
  s.final_object_target_position = arr(out.X_W_O_commanded.p);
  s.final_object_adapted_position = arr(out.X_W_O_adapted.p);
  s.final_object_target_rpy = rpy(out.X_W_O_commanded.R);
  s.final_object_adapted_rpy = rpy(out.X_W_O_adapted.R);
  s.max_object_slip = f.object.max_slip;
  s.max_pad_normal_force = f.object.max_normal_force;
  s.pad_normal_force_limit = f.pad_normal_force_limit;
  if (!f.object_final) return;
  const ObjectFinal& end = *f.object_final;
  s.final_object_position = arr(end.com_W);
  s.final_object_rpy = rpy(end.X_W_box.R);
  s.final_object_rotation = arr(lie::so3Log(end.X_W_box.R * motion.X_W_box_start.R.transpose()));
  if (f.goal_enabled) {
    s.goal_enabled = true;
    s.goal_position = arr(f.goal_position);
    s.goal_tolerance = f.goal_tolerance;
    const Vector3 error = end.X_W_box.p - f.goal_position;
    s.final_goal_offset = arr(error);
    s.final_goal_error = error.norm();
  }
}

void addMotion(const ControlLoop& loop, const MotionWatch& motion, RunSummary& s) {
  const pipeline::ControllerOutputs& out = loop.outputs();
  if (motion.started) {
    s.final_object_target_rotation = arr(motion.rotationSinceSwitch(out.X_W_O_commanded));
    s.final_object_adapted_rotation = arr(motion.rotationSinceSwitch(out.X_W_O_adapted));
  }
  s.shoulder_bind_time_s = motion.bind_time;
  s.target_rotation_at_bind = arr(motion.target_at_bind);
  s.adapted_rotation_at_bind = arr(motion.adapted_at_bind);
  s.max_adaptation_angle_before_bind = motion.max_angle_before_bind;
  s.max_adaptation_angle = motion.max_angle;
  s.max_adaptation_distance = motion.max_distance;
  s.max_adaptation_offset = arr(motion.max_offset);
}

void addCounters(const RunFacts& f, const ControlLoop& loop, RunSummary& s) {
  const LoopStatistics& st = loop.statistics();
  const pipeline::ControllerOutputs& out = loop.outputs();
  s.allocations_after_init = f.allocations_after_init;
  s.overruns = f.overruns;
  s.torque_clamps = out.torque_clamps;
  s.rate_clamps = out.rate_clamps;
  s.seiko_failures = st.seiko_failures;
  s.cycle_time_us = {st.cycle_us.quantile(0.5), st.cycle_us.quantile(0.99), st.cycle_us.max()};
  s.seiko_time_us = {st.seiko_us.quantile(0.5), st.seiko_us.quantile(0.99), st.seiko_us.max()};
  const auto& it = st.sqp_iterations;
  s.sqp_iterations = {static_cast<double>(it.quantile(0.5)), static_cast<double>(it.quantile(0.99)),
                      static_cast<double>(it.max())};
  s.sqp_iterations_mean = it.mean();
  s.seiko_budget_stops = st.seiko_budget_stops;
  s.seiko_soft_cycles = st.seiko_soft_cycles;
  s.seiko_diagnosis = inWords(st.seiko_diagnosis);
}

// The state machine's history in words: "t=1.234 idle->teleop request=teleop", and the faults.
void addEvents(const RunFacts& f, const ControlLoop& loop, RunSummary& s) {
  const StateMachine& sm = loop.stateMachine();
  s.final_mode = modeName(sm.mode());
  for (std::uint64_t i = sm.firstEvent(); i < sm.eventCount(); ++i) {
    const Event& e = sm.event(i);
    const bool request = e.request != Request::kNone;
    char line[128];
    std::snprintf(line, sizeof line, "t=%.3f %s->%s%s%s", static_cast<double>(e.cycle) * f.period,
                  modeName(e.from), modeName(e.to), request ? " request=" : "",
                  request ? toString(e.request) : "");
    std::string text = line;
    if (!e.accepted) {
      const std::string why = inWords(e.grasp);
      text += why.empty() ? " (refused)" : " (refused: " + why + ")";
      if (!why.empty()) s.refused_grasps.push_back(why);
    }
    s.events.push_back(std::move(text));
    if (e.fault != FaultCode::kNone) {
      s.faults.emplace_back(std::string(toString(e.fault)) + " (detail " +
                            std::to_string(e.fault_detail) + ")");
    }
  }
}

}  // namespace

RunSummary summarize(const RunFacts& f, const ControlLoop& loop, const MotionWatch& motion) {
  RunSummary s;
  s.scenario = f.scenario;
  s.backend = f.backend;
  s.seiko_enabled = f.seiko_enabled;
  s.seed = f.seed;
  s.cycles = loop.statistics().cycles;
  s.duration_s = static_cast<double>(s.cycles) * f.period;
  s.warnings = f.warnings;
  s.can_links = f.can_links;
  addLimits(loop, s);
  addObject(f, loop, motion, s);
  addMotion(loop, motion, s);
  addCounters(f, loop, s);
  addEvents(f, loop, s);
  return s;
}

}  // namespace bimanual::firmware
