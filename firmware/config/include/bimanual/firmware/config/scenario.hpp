// A scenario: one simulated run of the whole system (docs/scenarios.md). It names the system
// configuration, the object, how the run starts (arms already around the object, or free), the
// remote operator's script (the simulated Sigma.7 handles), the local operator's script (pushes
// on the object), the timed commands of the operator station, and overrides of any part. The
// loader also builds the run's whole simulation (Scenario::sim): the system's sim.yaml with the
// system's and the scenario's values applied, and a note (Scenario::overrides) for each value
// sim.yaml sets that the run replaces by another without a scenario key for it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bimanual/control/admittance/admittance.hpp"
#include "bimanual/firmware/config/system_config.hpp"
#include "bimanual/firmware/loop/commands.hpp"
#include "bimanual/sim_hal/world/config.hpp"

namespace bimanual::firmware {

// A cylindrical pin under the object (a connector's: sim::PinConfig): axis along the object's z,
// from the centre of its bottom face down `length` to the tip, with a hemispherical nose. Its mass
// is part of object.mass.
struct ScenarioPin {
  double radius = 0.0;  // m, 0 = none
  double length = 0.0;  // m, from the object's bottom face to the tip
};

struct ScenarioObject {
  Vector3 size{0.2, 0.25, 0.2};          // m, full edges; y is the distance between the pads
  double mass = 3.0;                     // kg
  Vector3 com_offset = Vector3::Zero();  // m, CoM from the geometric centre, object axes
  double mu = 0.5;                       // true pad-object friction (the simulation)
  Vector3 position{0.5, -0.3, 0.3};      // m, geometric centre at start, W
  bool table = true;                     // a table under the object (its pin's tip) at start
  ScenarioPin pin;
};

// A box in a stack squeezed between the pads, like books between two hands: the boxes stand side
// by side along -y (from the left pad towards the right one), the first against `object`, all as
// high as the object and centred on it in x and z.
struct ScenarioStackBox {
  Vector3 size{0.2, 0.25, 0.04};         // m
  double mass = 1.0;                     // kg
  Vector3 com_offset = Vector3::Zero();  // m, from the box's geometric centre
  double mu = 0.5;                       // pad-box friction (box-box: the smaller of the two)
};

// What the controller believes it holds (SEIKO's object, the wrench estimator's weight).
struct ScenarioObjectModel {
  double mass = 0.0;                     // kg
  Vector3 com_offset = Vector3::Zero();  // m, from object.position (W axes at start)
};

// A socket (a round hole in a fixed block, W z up) made of fixtures, since ODE has no hole:
// `sides` walls whose inner faces are tangent to the circle of `radius` (the polygon's flats, its
// tightest spot, are the hole's radius) and a bottom plate. `position` is the centre of the
// hole's bottom (where a pin's tip ends at full depth); the mouth is `depth` above it.
struct ScenarioSocket {
  bool enabled = false;
  Vector3 position = Vector3::Zero();  // m, W
  double radius = 0.0105;              // m, the hole's (inscribed) radius
  double depth = 0.03;                 // m
  double wall = 0.01;                  // m, the walls' and the bottom's thickness
  int sides = 12;                      // walls
  double mu = 0.2;                     // friction against the object (its pin)
};

// Without start_grasped: the arms start at the grasp's configuration with each pad backed off
// `opening` along its normal and both raised by `lift`, so the operator approaches and grasps.
struct ScenarioPregrasp {
  bool enabled = false;
  double opening = 0.05;  // m, per pad
  double lift = 0.05;     // m
};

// Where the object's geometric centre should end (W): the summary reports the error.
struct ScenarioGoal {
  bool enabled = false;
  Vector3 position = Vector3::Zero();  // m, W
  double tolerance = 0.005;            // m
};

struct TimedCommand {
  double t = 0.0;  // s
  Command command;
};

struct Scenario {
  std::string name;
  std::string source;
  double duration = 10.0;  // s
  SystemConfig system;
  ScenarioObject object;
  bool start_grasped = true;      // arms start with the pads on the object's sides
  ScenarioPregrasp pregrasp;      // only without start_grasped
  bool admittance = false;        // the local operator moves the object through the admittance
  double planning_mu = 0.0;       // SEIKO's friction coefficient (0: 0.8 * object.mu, a margin)
  double min_normal_force = 5.0;  // N, SEIKO's f_min
  std::vector<ScenarioStackBox> stack;  // from `object` towards the right pad
  ScenarioObjectModel model;            // default: the truth (the whole stack)
  ScenarioSocket socket;                // its walls and bottom are the last `sides` + 1 fixtures
  ScenarioGoal goal;
  admittance::AdmittanceConfig admittance_config;  // the paper's eqs. 9-10 (dt: the loop's)
  std::vector<TimedCommand> commands;              // sorted by t
  // The simulation of the run, complete (docs/scenarios.md, "The simulation"): sim.yaml, then the
  // robot from the system configuration, the object, stack, table, fixtures (with the socket's),
  // seed, model mismatch and operator scripts from the scenario. Built once at load: a change of
  // the fields above afterwards does not reach it. Only the arms' start configuration is left to
  // the backend (start_grasped, pregrasp: an IK solve on the arm models).
  sim::SimConfig sim;
  // Values of sim.yaml the run replaces although the file sets another one ("file:line:col: key:
  // ..."), for bimanual_fw to warn about; the values a scenario sets are in docs/scenarios.md.
  std::vector<std::string> overrides;

  // Geometric centre of box i of the stack (0 = object), W, at start.
  Vector3 stackBoxCentre(std::size_t i) const;
  // Where the pads grasp, W, at start: the middle of the stack, and its width (the pads' distance).
  Vector3 graspCentre() const;
  double graspWidth() const;
  double trueMass() const;
  Vector3 trueCom() const;  // W, at start
};

// The fixtures that make up `socket` (its walls, then its bottom).
std::vector<sim::FixtureConfig> socketFixtures(const ScenarioSocket& socket);

// Loads a scenario file; relative paths are resolved against its folder. Throws ConfigError.
Scenario loadScenario(const std::string& path);

}  // namespace bimanual::firmware
