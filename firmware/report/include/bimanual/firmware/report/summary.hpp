// The run's summary assembled from what the loop accumulated, the motion watch and the facts only
// the run knows (backend, seed, timing, the simulation's truth about the object). Shutdown only.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "bimanual/control/math/spatial.hpp"
#include "bimanual/firmware/loop/control_loop.hpp"
#include "bimanual/firmware/report/motion_watch.hpp"
#include "bimanual/firmware/report/run_summary.hpp"

namespace bimanual::firmware {

// The object's figures over the run, from the simulation's truth (all zero / false when nobody
// watched it, as with --backend can).
struct ObjectFigures {
  Vector3 start = Vector3::Zero();  // CoM at the start, W
  bool dropped = false;
  double max_slip = 0.0;            // m, relative to the left hand, since the grasp
  double max_friction_ratio = 0.0;  // |f_t| / (mu f_n), max over time and pads
  double max_normal_force = 0.0;    // N, the pads' real normal force (low-passed)
};

// Where the simulated object ended (absent: this process cannot see it).
struct ObjectFinal {
  Vector3 com_W = Vector3::Zero();  // CoM of the object (of the whole stack)
  SE3 X_W_box;                      // pose of the object's box
};

struct RunFacts {
  std::string scenario, backend;
  bool seiko_enabled = true;
  std::uint64_t seed = 0;
  double period = 1e-3;  // s, the loop's
  std::uint64_t overruns = 0;
  std::uint64_t allocations_after_init = 0;
  double pad_normal_force_limit = 0.0;  // N, SEIKO's f_max
  bool goal_enabled = false;            // the scenario's goal for the object's centre
  Vector3 goal_position = Vector3::Zero();
  double goal_tolerance = 0.0;
  ObjectFigures object;
  std::optional<ObjectFinal> object_final;
  std::vector<std::string> warnings;
  std::vector<CanLinkSummary> can_links;
};

RunSummary summarize(const RunFacts& facts, const ControlLoop& loop, const MotionWatch& motion);

}  // namespace bimanual::firmware
