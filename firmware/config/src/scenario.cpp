#include "bimanual/firmware/config/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "bimanual/firmware/config/sim_config.hpp"

namespace bimanual::firmware {
namespace {

constexpr double kInf = ConfigNode::kInf;

void readPin(const ConfigNode& n, ScenarioObject& o) {
  n.rejectUnknownKeys({"radius", "length"});
  ScenarioPin& p = o.pin;
  p.radius = n.number("radius", 0.001, 0.5 * std::min(o.size.x(), o.size.y()));
  if (p.radius > 0.5 * o.size.z()) {
    throw ConfigError(n.where("radius") + "at most half the object's height (the nose's cap " +
                      "lies inside the object)");
  }
  p.length = n.number("length", 0.0, 1.0);
  if (!(p.length > p.radius)) {
    throw ConfigError(n.where("length") + "must exceed the radius (the nose is a hemisphere)");
  }
}

void readObject(const ConfigNode& n, ScenarioObject& o) {
  n.rejectUnknownKeys({"size", "mass", "com_offset", "mu", "position", "table", "pin"});
  o.size = n.vectorOr<3>("size", o.size, 0.01, 2.0);
  o.mass = n.numberOr("mass", o.mass, 0.01, 50.0);
  o.com_offset = n.vectorOr<3>("com_offset", o.com_offset, -1.0, 1.0);
  o.mu = n.numberOr("mu", o.mu, 0.0, 5.0);
  o.position = n.vectorOr<3>("position", o.position, -3.0, 3.0);
  o.table = n.booleanOr("table", o.table);
  for (int i = 0; i < 3; ++i) {
    if (std::abs(o.com_offset(i)) > 0.5 * o.size(i)) {
      throw ConfigError(n.where("com_offset") + "the centre of mass must lie inside the object");
    }
  }
  if (n.has("pin")) readPin(n.child("pin"), o);
}

ScenarioStackBox readStackBox(const ConfigNode& n, const ScenarioObject& object) {
  n.rejectUnknownKeys({"size", "mass", "com_offset", "mu"});
  ScenarioStackBox b;
  b.size = n.vectorOr<3>("size", object.size, 0.01, 2.0);
  b.mass = n.numberOr("mass", b.mass, 0.01, 50.0);
  b.com_offset = n.vectorOr<3>("com_offset", b.com_offset, -1.0, 1.0);
  b.mu = n.numberOr("mu", object.mu, 0.0, 5.0);
  if (b.size.z() != object.size.z()) {
    throw ConfigError(n.where("size") +
                      "a stacked box must be as high as the object (z): all stand on the table");
  }
  for (int i = 0; i < 3; ++i) {
    if (std::abs(b.com_offset(i)) > 0.5 * b.size(i)) {
      throw ConfigError(n.where("com_offset") + "the centre of mass must lie inside the box");
    }
  }
  return b;
}

sim::FixtureConfig readFixture(const ConfigNode& n) {
  n.rejectUnknownKeys({"size", "position", "yaw", "mu"});
  sim::FixtureConfig f;
  f.size = n.vectorOr<3>("size", Vector3(0.1, 0.1, 0.1), 0.001, 3.0);
  f.position = n.vectorOr<3>("position", Vector3(0.5, -0.3, 0.25), -3.0, 3.0);
  f.yaw = n.numberOr("yaw", 0.0, -M_PI, M_PI);
  f.mu = n.numberOr("mu", 0.3, 0.0, 5.0);
  return f;
}

void readPregrasp(const ConfigNode& n, ScenarioPregrasp& p) {
  n.rejectUnknownKeys({"opening", "lift"});
  p.enabled = true;
  p.opening = n.numberOr("opening", p.opening, 0.0, 0.3);
  p.lift = n.numberOr("lift", p.lift, -0.3, 0.3);
}

void readSocket(const ConfigNode& n, const ScenarioObject& object, ScenarioSocket& s) {
  n.rejectUnknownKeys({"position", "radius", "depth", "wall", "sides", "mu"});
  s.enabled = true;
  s.position = n.vector<3>("position", -3.0, 3.0);
  s.radius = n.numberOr("radius", s.radius, 0.001, 0.5);
  s.depth = n.numberOr("depth", s.depth, 0.001, 1.0);
  s.wall = n.numberOr("wall", s.wall, 0.001, 0.5);
  s.sides = static_cast<int>(n.integerOr("sides", s.sides, 6, sim::kMaxFixtures - 1));
  s.mu = n.numberOr("mu", s.mu, 0.0, 5.0);
  if (object.pin.radius > 0.0 && !(s.radius > object.pin.radius)) {
    throw ConfigError(n.where("radius") + "the hole must be wider than the object's pin (" +
                      std::to_string(object.pin.radius) + " m)");
  }
}

void readGoal(const ConfigNode& n, ScenarioGoal& g) {
  n.rejectUnknownKeys({"position", "tolerance"});
  g.enabled = true;
  g.position = n.vector<3>("position", -3.0, 3.0);
  g.tolerance = n.numberOr("tolerance", g.tolerance, 1e-5, 1.0);
}

void readAdmittance(const ConfigNode& n, admittance::AdmittanceConfig& a) {
  n.rejectUnknownKeys({"inertia", "stiffness", "damping", "bound_by_feasibility",
                       "feasibility_radius_angular", "feasibility_radius_linear"});
  a.inertia = n.vectorOr<6>("inertia", a.inertia, 1e-3, 1e4);
  a.stiffness = n.vectorOr<6>("stiffness", a.stiffness, 0.0, 1e6);
  a.damping = n.vectorOr<6>("damping", a.damping, 0.0, 1e6);
  a.bound_by_feasibility = n.booleanOr("bound_by_feasibility", a.bound_by_feasibility);
  a.feasibility_radius_angular =
      n.numberOr("feasibility_radius_angular", a.feasibility_radius_angular, 1e-4, 3.14);
  a.feasibility_radius_linear =
      n.numberOr("feasibility_radius_linear", a.feasibility_radius_linear, 1e-5, 1.0);
}

std::uint8_t modeId(const ConfigNode& n, const std::string& key) {
  const std::string name = n.string(key);
  const auto mode = modeFromName(name);
  if (!mode || *mode == Mode::kBoot || *mode == Mode::kFault) {
    throw ConfigError(n.where(key) + "unknown or non-requestable mode '" + name +
                      "' (idle, teleop, bimanual, release)");
  }
  return static_cast<std::uint8_t>(*mode);
}

TimedCommand readCommand(const ConfigNode& n) {
  n.rejectUnknownKeys({"t", "mode", "reset", "object_target", "hand", "hand_target"});
  TimedCommand tc;
  tc.t = n.number("t", 0.0, kInf);
  Command& c = tc.command;
  if (n.has("mode")) {
    c.kind = static_cast<std::uint8_t>(CommandKind::kModeSwitch);
    c.mode = modeId(n, "mode");
  } else if (n.has("reset")) {
    c.kind = static_cast<std::uint8_t>(CommandKind::kReset);
  } else if (n.has("object_target") || n.has("hand_target")) {
    const bool object = n.has("object_target");
    c.kind =
        static_cast<std::uint8_t>(object ? CommandKind::kObjectTarget : CommandKind::kHandTarget);
    const SE3 X = readPose(n.child(object ? "object_target" : "hand_target"));
    const Eigen::Quaterniond q(X.R);
    c.position_W = {X.p.x(), X.p.y(), X.p.z()};
    c.orientation_W = {q.w(), q.x(), q.y(), q.z()};
    if (!object) {
      const std::string hand = n.string("hand");
      if (hand != "left" && hand != "right") {
        throw ConfigError(n.where("hand") + "expected 'left' or 'right', got '" + hand + "'");
      }
      c.hand = hand == "left" ? 0 : 1;
    }
  } else {
    throw ConfigError(n.where() +
                      "a command needs one of: mode, reset, object_target, hand_target");
  }
  return tc;
}

}  // namespace

namespace {

void readFixtures(const ConfigNode& root, Scenario& s) {
  std::vector<sim::FixtureConfig>& fixtures = s.sim.fixtures;
  if (root.has("fixtures")) {
    const YAML::Node& list = root.raw()["fixtures"];
    if (!list.IsSequence()) throw ConfigError(root.where("fixtures") + "expected a list");
    if (list.size() > static_cast<std::size_t>(sim::kMaxFixtures)) {
      throw ConfigError(root.where("fixtures") + "at most " + std::to_string(sim::kMaxFixtures) +
                        " fixtures");
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
      fixtures.push_back(
          readFixture(ConfigNode(list[i], root.file(), "fixtures[" + std::to_string(i) + "]")));
    }
  }
  if (root.has("socket")) {
    readSocket(root.child("socket"), s.object, s.socket);
    const std::vector<sim::FixtureConfig> parts = socketFixtures(s.socket);
    if (fixtures.size() + parts.size() > static_cast<std::size_t>(sim::kMaxFixtures)) {
      throw ConfigError(root.where("socket") + "its " + std::to_string(parts.size()) +
                        " parts and the " + std::to_string(fixtures.size()) +
                        " fixtures exceed the " + std::to_string(sim::kMaxFixtures) +
                        " the simulation holds");
    }
    fixtures.insert(fixtures.end(), parts.begin(), parts.end());
  }
}

template <class Read>
void readList(const ConfigNode& root, const std::string& key, Read read) {
  if (!root.has(key)) return;
  const YAML::Node& list = root.raw()[key];
  if (!list.IsSequence()) throw ConfigError(root.where(key) + "expected a list");
  for (std::size_t i = 0; i < list.size(); ++i) {
    read(ConfigNode(list[i], root.file(), key + "[" + std::to_string(i) + "]"));
  }
}

std::string text(double x) {
  std::ostringstream out;
  out << std::setprecision(10) << x;
  return out.str();
}
std::string text(bool b) { return b ? "true" : "false"; }
std::string text(const std::string& p) { return "'" + p + "'"; }
std::string text(const Vector3& v) {
  return "[" + text(v.x()) + ", " + text(v.y()) + ", " + text(v.z()) + "]";
}

// The run's value of a sim.yaml key that the scenario replaces without a scenario key for it: a
// note when the file sets another value, so that sim.yaml never seems to say what the run does not.
template <class T>
void replace(const ConfigNode& sim_yaml, const std::string& key, T& value, const T& run_value,
             const std::string& source, Scenario& s) {
  if (sim_yaml.has(key) && !(value == run_value)) {
    s.overrides.push_back(sim_yaml.where(key) + text(value) + " is overridden by " +
                          text(run_value) + " (" + source + ")");
  }
  value = run_value;
}

// The system configuration is the one source of the robot's description and of the step: the
// simulated arms are the controller's model, and the world steps once per control cycle.
void simulateTheSystem(const ConfigNode& sim_yaml, Scenario& s) {
  const RobotConfig& robot = s.system.robot;
  const std::string& file = s.system.source;
  sim::SimConfig& c = s.sim;
  replace(sim_yaml, "urdf", c.urdf_path, robot.urdf_path, "robot.urdf of " + file, s);
  replace(sim_yaml, "hand_frame", c.hand_frame, robot.hand_frame, "robot.hand_frame of " + file, s);
  c.base_link = robot.base_link;  // no sim.yaml keys: the URDF's chain is the system's
  c.lumped_joints = robot.lumped_joints;
  // The right base's distance along -y (makeSimBackend refuses any other placement).
  replace(sim_yaml, "arm_spacing", c.arm_spacing, -robot.X_W_base_right.p.y(),
          "-robot.right_base.position.y of " + file, s);
  replace(sim_yaml, "gravity", c.gravity, Vector3(robot.gravity_W), "robot.gravity of " + file, s);
  replace(sim_yaml, "dt", c.dt, s.system.loop.period, "loop.period_s of " + file, s);
}

ConfigNode childOrEmpty(const ConfigNode& n, const std::string& key) {
  if (n.has(key)) return n.child(key);
  return ConfigNode(YAML::Node(YAML::NodeType::Map), n.file(), key);
}

// The scenario's object, stack and table (docs/scenarios.md: they replace sim.yaml's box and
// table position); the object is always there and upright.
void simulateTheObject(const ConfigNode& sim_yaml, Scenario& s) {
  sim::SimConfig& c = s.sim;
  const ScenarioObject& o = s.object;
  const ConfigNode box = childOrEmpty(sim_yaml, "box");
  replace(box, "enabled", c.box_enabled, true, "the scenario's object", s);
  c.box.size = o.size;
  c.box.mass = o.mass;
  c.box.com_offset = o.com_offset;
  c.box.mu = o.mu;
  c.box.position = o.position;
  replace(box, "yaw", c.box.yaw, 0.0, "the scenario's object (upright, axes of W)", s);
  c.box.pin.radius = o.pin.radius;
  c.box.pin.length = o.pin.length;
  c.table.enabled = o.table;
  c.table.top_centre = o.position - Vector3(0.0, 0.0, 0.5 * o.size.z() + o.pin.length + 0.001);
  for (std::size_t i = 0; i < s.stack.size(); ++i) {
    sim::BoxConfig b;
    b.size = s.stack[i].size;
    b.mass = s.stack[i].mass;
    b.com_offset = s.stack[i].com_offset;
    b.mu = s.stack[i].mu;
    b.position = s.stackBoxCentre(i + 1);
    b.yaw = 0.0;
    c.extra_boxes.push_back(b);
  }
}

// What the simulation takes from the scenario's own keys (docs/scenarios.md, "The simulation").
void readSimulationKeys(const ConfigNode& root, Scenario& s) {
  sim::SimConfig& c = s.sim;
  c.seed = static_cast<std::uint64_t>(root.integerOr("seed", 1, 0, 1 << 30));
  c.remote_script =
      root.has("remote_operator") ? resolvePath(root.file(), root.string("remote_operator")) : "";
  c.local_script =
      root.has("local_operator") ? resolvePath(root.file(), root.string("local_operator")) : "";
  c.mismatch.enabled = root.booleanOr("model_mismatch", false);
  c.mismatch.mass_fraction = root.numberOr("mismatch_fraction", 0.2, 0.0, 0.9);
  c.mismatch.com_fraction = c.mismatch.mass_fraction;
  readFixtures(root, s);
}

// robot: another description for this scenario (the system's bases, gravity and limits stay).
void readScenarioRobot(const ConfigNode& n, const std::string& path, RobotConfig& robot) {
  n.rejectUnknownKeys({"urdf", "base_link", "hand_frame", "lumped_joints"});
  readRobotDescription(n, path, robot);
}

}  // namespace

Scenario loadScenario(const std::string& path) {
  Scenario s;
  s.source = path;
  const ConfigNode root = ConfigNode::loadFile(path);
  root.rejectUnknownKeys({"name",           "duration_s",
                          "seed",           "system",
                          "robot",          "object",
                          "start_grasped",  "remote_operator",
                          "local_operator", "admittance",
                          "planning_mu",    "min_normal_force",
                          "model_mismatch", "mismatch_fraction",
                          "seiko",          "fic",
                          "commands",       "stack",
                          "object_model",   "admittance_params",
                          "pregrasp",       "fixtures",
                          "socket",         "goal"});
  s.name = root.string("name");
  s.duration = root.number("duration_s", 0.001, 3600.0);
  s.system =
      loadSystemConfig(resolvePath(path, root.stringOr("system", "../config/bimanual.yaml")));
  if (root.has("robot")) readScenarioRobot(root.child("robot"), path, s.system.robot);
  const ConfigNode sim_yaml = loadSimSection(s.system.sim_config_path);
  s.sim = readSimConfig(sim_yaml);
  if (root.has("object")) readObject(root.child("object"), s.object);
  s.start_grasped = root.booleanOr("start_grasped", s.start_grasped);
  if (root.has("pregrasp")) {
    if (s.start_grasped) {
      throw ConfigError(root.where("pregrasp") + "needs start_grasped: false");
    }
    readPregrasp(root.child("pregrasp"), s.pregrasp);
  }
  readSimulationKeys(root, s);
  if (root.has("goal")) readGoal(root.child("goal"), s.goal);
  s.admittance = root.booleanOr("admittance", s.admittance);
  s.planning_mu = root.numberOr("planning_mu", 0.8 * s.object.mu, 0.01, 5.0);
  s.min_normal_force = root.numberOr("min_normal_force", s.min_normal_force, 0.0, 1000.0);
  readList(root, "stack",
           [&s](const ConfigNode& n) { s.stack.push_back(readStackBox(n, s.object)); });
  s.model.mass = s.trueMass();
  s.model.com_offset = s.trueCom() - s.object.position;
  if (root.has("object_model")) {
    const ConfigNode m = root.child("object_model");
    m.rejectUnknownKeys({"mass", "com_offset"});
    s.model.mass = m.numberOr("mass", s.model.mass, 0.01, 100.0);
    s.model.com_offset = m.vectorOr<3>("com_offset", s.model.com_offset, -1.0, 1.0);
  }
  if (root.has("admittance_params"))
    readAdmittance(root.child("admittance_params"), s.admittance_config);
  // Scenario-level overrides of the part files, same keys.
  if (root.has("seiko")) readSeikoConfig(root.child("seiko"), s.system.seiko);
  if (root.has("fic")) readFicParams(root.child("fic"), s.system.fic);
  s.system.seiko.object.mass = s.model.mass;
  s.system.seiko.object.contact.mu = s.planning_mu;
  s.system.seiko.object.contact.f_min = s.min_normal_force;
  readList(root, "commands", [&s](const ConfigNode& n) { s.commands.push_back(readCommand(n)); });
  std::stable_sort(s.commands.begin(), s.commands.end(),
                   [](const TimedCommand& a, const TimedCommand& b) { return a.t < b.t; });
  simulateTheSystem(sim_yaml, s);
  simulateTheObject(sim_yaml, s);
  return s;
}

std::vector<sim::FixtureConfig> socketFixtures(const ScenarioSocket& socket) {
  std::vector<sim::FixtureConfig> parts;
  const int n = socket.sides;
  const double r = socket.radius, w = socket.wall;
  // Each wall is as long as the polygon's side at its outer face, so that neighbours overlap at
  // the corners and the ring has no gap.
  const double side = 2.0 * (r + w) * std::tan(M_PI / n);
  for (int k = 0; k < n; ++k) {
    const double yaw = 2.0 * M_PI * k / n;
    sim::FixtureConfig f;
    f.size = Vector3(w, side, socket.depth);
    f.position = socket.position + Vector3((r + 0.5 * w) * std::cos(yaw),
                                           (r + 0.5 * w) * std::sin(yaw), 0.5 * socket.depth);
    f.yaw = std::remainder(yaw, 2.0 * M_PI);
    f.mu = socket.mu;
    parts.push_back(f);
  }
  sim::FixtureConfig bottom;
  const double outer = 2.0 * (r + w);
  bottom.size = Vector3(outer, outer, w);
  bottom.position = socket.position - Vector3(0.0, 0.0, 0.5 * w);
  bottom.mu = socket.mu;
  parts.push_back(bottom);
  return parts;
}

Vector3 Scenario::stackBoxCentre(std::size_t i) const {
  Vector3 c = object.position;
  double previous = object.size.y();
  for (std::size_t k = 0; k < i && k < stack.size(); ++k) {
    c.y() -= 0.5 * previous + 0.5 * stack[k].size.y();
    previous = stack[k].size.y();
  }
  return c;
}

double Scenario::graspWidth() const {
  double width = object.size.y();
  for (const auto& b : stack) width += b.size.y();
  return width;
}

Vector3 Scenario::graspCentre() const {
  Vector3 c = object.position;
  c.y() += 0.5 * object.size.y() - 0.5 * graspWidth();
  return c;
}

double Scenario::trueMass() const {
  double m = object.mass;
  for (const auto& b : stack) m += b.mass;
  return m;
}

Vector3 Scenario::trueCom() const {
  Vector3 sum = object.mass * (object.position + object.com_offset);
  for (std::size_t i = 0; i < stack.size(); ++i) {
    sum += stack[i].mass * (stackBoxCentre(i + 1) + stack[i].com_offset);
  }
  return sum / trueMass();
}

}  // namespace bimanual::firmware
