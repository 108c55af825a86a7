#include "bimanual/firmware/config/scenario.hpp"

#include <algorithm>
#include <cmath>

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

ScenarioFixture readFixture(const ConfigNode& n) {
  n.rejectUnknownKeys({"size", "position", "yaw", "mu"});
  ScenarioFixture f;
  f.size = n.vectorOr<3>("size", f.size, 0.001, 3.0);
  f.position = n.vectorOr<3>("position", f.position, -3.0, 3.0);
  f.yaw = n.numberOr("yaw", f.yaw, -M_PI, M_PI);
  f.mu = n.numberOr("mu", f.mu, 0.0, 5.0);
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
  s.sides = static_cast<int>(n.integerOr("sides", s.sides, 6, kMaxScenarioFixtures - 1));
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
  n.rejectUnknownKeys({"inertia", "stiffness", "damping", "bound_by_feasibility"});
  a.inertia = n.vectorOr<6>("inertia", a.inertia, 1e-3, 1e4);
  a.stiffness = n.vectorOr<6>("stiffness", a.stiffness, 0.0, 1e6);
  a.damping = n.vectorOr<6>("damping", a.damping, 0.0, 1e6);
  a.bound_by_feasibility = n.booleanOr("bound_by_feasibility", a.bound_by_feasibility);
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

Scenario loadScenario(const std::string& path) {
  Scenario s;
  s.source = path;
  const ConfigNode root = ConfigNode::loadFile(path);
  root.rejectUnknownKeys({"name",
                          "duration_s",
                          "seed",
                          "system",
                          "object",
                          "start_grasped",
                          "remote_operator",
                          "local_operator",
                          "admittance",
                          "planning_mu",
                          "min_normal_force",
                          "model_mismatch",
                          "mismatch_fraction",
                          "seiko",
                          "fic",
                          "commands",
                          "stack",
                          "object_model",
                          "admittance_params",
                          "pregrasp",
                          "fixtures",
                          "socket",
                          "goal"});
  s.name = root.string("name");
  s.duration = root.number("duration_s", 0.001, 3600.0);
  s.seed = static_cast<std::uint64_t>(root.integerOr("seed", 1, 0, 1 << 30));
  s.system =
      loadSystemConfig(resolvePath(path, root.stringOr("system", "../config/bimanual.yaml")));
  if (root.has("object")) readObject(root.child("object"), s.object);
  s.start_grasped = root.booleanOr("start_grasped", s.start_grasped);
  if (root.has("pregrasp")) {
    if (s.start_grasped) {
      throw ConfigError(root.where("pregrasp") + "needs start_grasped: false");
    }
    readPregrasp(root.child("pregrasp"), s.pregrasp);
  }
  if (root.has("fixtures")) {
    const YAML::Node& list = root.raw()["fixtures"];
    if (!list.IsSequence()) throw ConfigError(root.where("fixtures") + "expected a list");
    if (list.size() > static_cast<std::size_t>(kMaxScenarioFixtures)) {
      throw ConfigError(root.where("fixtures") + "at most " + std::to_string(kMaxScenarioFixtures) +
                        " fixtures");
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
      s.fixtures.push_back(
          readFixture(ConfigNode(list[i], path, "fixtures[" + std::to_string(i) + "]")));
    }
  }
  if (root.has("socket")) {
    readSocket(root.child("socket"), s.object, s.socket);
    const std::vector<ScenarioFixture> parts = socketFixtures(s.socket);
    if (s.fixtures.size() + parts.size() > static_cast<std::size_t>(kMaxScenarioFixtures)) {
      throw ConfigError(root.where("socket") + "its " + std::to_string(parts.size()) +
                        " parts and the " + std::to_string(s.fixtures.size()) +
                        " fixtures exceed the " + std::to_string(kMaxScenarioFixtures) +
                        " the simulation holds");
    }
    s.fixtures.insert(s.fixtures.end(), parts.begin(), parts.end());
  }
  if (root.has("goal")) readGoal(root.child("goal"), s.goal);
  if (root.has("remote_operator"))
    s.remote_script = resolvePath(path, root.string("remote_operator"));
  if (root.has("local_operator")) s.local_script = resolvePath(path, root.string("local_operator"));
  s.admittance = root.booleanOr("admittance", s.admittance);
  s.planning_mu = root.numberOr("planning_mu", 0.8 * s.object.mu, 0.01, 5.0);
  s.min_normal_force = root.numberOr("min_normal_force", s.min_normal_force, 0.0, 1000.0);
  s.model_mismatch = root.booleanOr("model_mismatch", s.model_mismatch);
  s.mismatch_fraction = root.numberOr("mismatch_fraction", s.mismatch_fraction, 0.0, 0.9);
  if (root.has("stack")) {
    const YAML::Node& list = root.raw()["stack"];
    if (!list.IsSequence()) throw ConfigError(root.where("stack") + "expected a list");
    for (std::size_t i = 0; i < list.size(); ++i) {
      s.stack.push_back(
          readStackBox(ConfigNode(list[i], path, "stack[" + std::to_string(i) + "]"), s.object));
    }
  }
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
  if (root.has("commands")) {
    const YAML::Node& list = root.raw()["commands"];
    if (!list.IsSequence()) throw ConfigError(root.where("commands") + "expected a list");
    for (std::size_t i = 0; i < list.size(); ++i) {
      s.commands.push_back(
          readCommand(ConfigNode(list[i], path, "commands[" + std::to_string(i) + "]")));
    }
  }
  std::stable_sort(s.commands.begin(), s.commands.end(),
                   [](const TimedCommand& a, const TimedCommand& b) { return a.t < b.t; });
  return s;
}

std::vector<ScenarioFixture> socketFixtures(const ScenarioSocket& socket) {
  std::vector<ScenarioFixture> parts;
  const int n = socket.sides;
  const double r = socket.radius, w = socket.wall;
  // Each wall is as long as the polygon's side at its outer face, so that neighbours overlap at
  // the corners and the ring has no gap.
  const double side = 2.0 * (r + w) * std::tan(M_PI / n);
  for (int k = 0; k < n; ++k) {
    const double yaw = 2.0 * M_PI * k / n;
    ScenarioFixture f;
    f.size = Vector3(w, side, socket.depth);
    f.position = socket.position + Vector3((r + 0.5 * w) * std::cos(yaw),
                                           (r + 0.5 * w) * std::sin(yaw), 0.5 * socket.depth);
    f.yaw = std::remainder(yaw, 2.0 * M_PI);
    f.mu = socket.mu;
    parts.push_back(f);
  }
  ScenarioFixture bottom;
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
