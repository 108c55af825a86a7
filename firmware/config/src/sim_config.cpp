#include "bimanual/firmware/config/sim_config.hpp"

#include "bimanual/firmware/config/system_config.hpp"

namespace bimanual::firmware {
namespace {

constexpr double kInf = ConfigNode::kInf;

// Strictly positive: ConfigNode's ranges are closed, and a zero mass or step is meaningless.
double positiveOr(const ConfigNode& n, const std::string& key, double fallback) {
  if (!n.has(key)) return fallback;
  const double x = n.number(key);
  if (!(x > 0.0)) throw ConfigError(n.where(key) + "must be > 0, got " + n.raw()[key].Scalar());
  return x;
}

double nonNegativeOr(const ConfigNode& n, const std::string& key, double fallback) {
  return n.numberOr(key, fallback, 0.0, kInf);
}

// A path relative to the file's folder; empty stays empty (no file).
std::string pathOr(const ConfigNode& n, const std::string& key, const std::string& fallback) {
  const std::string p = n.stringOr(key, fallback);
  return p.empty() ? p : resolvePath(n.file(), p);
}

void readArm(const ConfigNode& n, sim::ArmSimConfig& a) {
  n.rejectUnknownKeys({"compensates_gravity", "q_init", "noise"});
  a.compensates_gravity = n.booleanOr("compensates_gravity", a.compensates_gravity);
  a.q_init = n.vectorOr<hal::kArmJoints>("q_init", a.q_init);
  if (!n.has("noise")) return;
  const ConfigNode z = n.child("noise");
  z.rejectUnknownKeys({"q", "dq", "tau", "force", "torque"});
  a.noise.q = nonNegativeOr(z, "q", a.noise.q);
  a.noise.dq = nonNegativeOr(z, "dq", a.noise.dq);
  a.noise.tau = nonNegativeOr(z, "tau", a.noise.tau);
  a.noise.force = nonNegativeOr(z, "force", a.noise.force);
  a.noise.torque = nonNegativeOr(z, "torque", a.noise.torque);
}

void readArms(const ConfigNode& n, sim::SimConfig& c) {
  n.rejectUnknownKeys({"left", "right"});
  if (n.has("left")) readArm(n.child("left"), c.arms[0]);
  if (n.has("right")) readArm(n.child("right"), c.arms[1]);
}

void readPlant(const ConfigNode& n, sim::JointPlantConfig& p) {
  n.rejectUnknownKeys({"armature", "viscous", "coulomb"});
  p.armature = n.vectorOr<hal::kArmJoints>("armature", p.armature, 0.0, kInf);
  p.viscous = n.vectorOr<hal::kArmJoints>("viscous", p.viscous);
  p.coulomb = n.vectorOr<hal::kArmJoints>("coulomb", p.coulomb);
}

void readStepper(const ConfigNode& n, sim::StepperConfig& s) {
  n.rejectUnknownKeys({"method", "iterations"});
  const std::string method =
      n.stringOr("method", s.method == sim::Stepper::kQuick ? "quick" : "direct");
  if (method != "direct" && method != "quick") {
    throw ConfigError(n.where("method") +
                      "must be 'direct' (dWorldStep) or 'quick' (dWorldQuickStep), not '" + method +
                      "'");
  }
  s.method = method == "quick" ? sim::Stepper::kQuick : sim::Stepper::kDirect;
  s.iterations = n.integerOr("iterations", s.iterations, 1, 1000);
}

void readContact(const ConfigNode& n, sim::ContactConfig& c) {
  n.rejectUnknownKeys({"soft_erp", "soft_cfm", "max_contacts_per_pair"});
  c.soft_erp = positiveOr(n, "soft_erp", c.soft_erp);
  c.soft_cfm = nonNegativeOr(n, "soft_cfm", c.soft_cfm);
  c.max_contacts_per_pair = n.integerOr("max_contacts_per_pair", c.max_contacts_per_pair, 1, 8);
}

void readBox(const ConfigNode& n, sim::SimConfig& c) {
  n.rejectUnknownKeys({"enabled", "size", "mass", "com_offset", "mu", "position", "yaw"});
  sim::BoxConfig& b = c.box;
  c.box_enabled = n.booleanOr("enabled", c.box_enabled);
  b.size = n.vectorOr<3>("size", b.size);
  if ((b.size.array() <= 0.0).any()) {
    throw ConfigError(n.where("size") + "every edge must be > 0");
  }
  b.mass = positiveOr(n, "mass", b.mass);
  b.com_offset = n.vectorOr<3>("com_offset", b.com_offset);
  b.mu = nonNegativeOr(n, "mu", b.mu);
  b.position = n.vectorOr<3>("position", b.position);
  b.yaw = n.numberOr("yaw", b.yaw);
}

void readTable(const ConfigNode& n, sim::TableConfig& t) {
  n.rejectUnknownKeys({"enabled", "size", "top_centre", "mu"});
  t.enabled = n.booleanOr("enabled", t.enabled);
  t.size = n.vectorOr<3>("size", t.size);
  t.top_centre = n.vectorOr<3>("top_centre", t.top_centre);
  t.mu = nonNegativeOr(n, "mu", t.mu);
}

void readMismatch(const ConfigNode& n, sim::MismatchConfig& m) {
  n.rejectUnknownKeys({"enabled", "mass_fraction", "com_fraction"});
  m.enabled = n.booleanOr("enabled", m.enabled);
  m.mass_fraction = nonNegativeOr(n, "mass_fraction", m.mass_fraction);
  if (!(m.mass_fraction < 1.0)) {
    throw ConfigError(n.where("mass_fraction") + "must be < 1 (a mass stays positive)");
  }
  m.com_fraction = nonNegativeOr(n, "com_fraction", m.com_fraction);
}

void readHapticLimits(const ConfigNode& n, hal::HapticLimits& l) {
  n.rejectUnknownKeys({"max_force", "max_torque", "max_gripper_force", "workspace_radius"});
  l.max_force = positiveOr(n, "max_force", l.max_force);
  l.max_torque = positiveOr(n, "max_torque", l.max_torque);
  l.max_gripper_force = positiveOr(n, "max_gripper_force", l.max_gripper_force);
  l.workspace_radius = positiveOr(n, "workspace_radius", l.workspace_radius);
}

// Each delay alone against the delay lines at the file's dt, so that the error names its key.
void checkHapticDelays(const ConfigNode& n, const sim::HapticSimConfig& d, double dt) {
  sim::HapticSimConfig command_only = d, feedback_only = d;
  command_only.feedback_delay = 0.0;
  feedback_only.command_delay = 0.0;
  if (const std::string e = sim::hapticDelayError(command_only, dt); !e.empty()) {
    throw ConfigError(n.where("command_delay") + e);
  }
  if (const std::string e = sim::hapticDelayError(feedback_only, dt); !e.empty()) {
    throw ConfigError(n.where("feedback_delay") + e);
  }
}

void readHaptic(const ConfigNode& n, double dt, sim::HapticSimConfig& d) {
  n.rejectUnknownKeys({"mass", "damping", "inertia", "angular_damping", "hand_stiffness",
                       "hand_damping", "hand_rot_stiffness", "hand_rot_damping", "wall_stiffness",
                       "command_delay", "feedback_delay", "limits"});
  d.mass = positiveOr(n, "mass", d.mass);
  d.damping = nonNegativeOr(n, "damping", d.damping);
  d.inertia = positiveOr(n, "inertia", d.inertia);
  d.angular_damping = nonNegativeOr(n, "angular_damping", d.angular_damping);
  d.hand_stiffness = nonNegativeOr(n, "hand_stiffness", d.hand_stiffness);
  d.hand_damping = nonNegativeOr(n, "hand_damping", d.hand_damping);
  d.hand_rot_stiffness = nonNegativeOr(n, "hand_rot_stiffness", d.hand_rot_stiffness);
  d.hand_rot_damping = nonNegativeOr(n, "hand_rot_damping", d.hand_rot_damping);
  d.wall_stiffness = nonNegativeOr(n, "wall_stiffness", d.wall_stiffness);
  d.command_delay = nonNegativeOr(n, "command_delay", d.command_delay);
  d.feedback_delay = nonNegativeOr(n, "feedback_delay", d.feedback_delay);
  checkHapticDelays(n, d, dt);
  if (n.has("limits")) readHapticLimits(n.child("limits"), d.limits);
}

sim::PadMode readPadMode(const ConfigNode& n, sim::PadMode fallback) {
  const std::string mode =
      n.stringOr("pad_mode", fallback == sim::PadMode::kArms ? "arms" : "free_pads");
  if (mode != "arms" && mode != "free_pads") {
    throw ConfigError(n.where("pad_mode") + "must be 'arms' or 'free_pads', not '" + mode + "'");
  }
  return mode == "arms" ? sim::PadMode::kArms : sim::PadMode::kFreePads;
}

// The scalar settings of the world: model, frames, step, seed, pads, floor, scripts.
void readWorld(const ConfigNode& n, sim::SimConfig& c) {
  c.urdf_path = pathOr(n, "urdf", kDefaultSimUrdf);
  c.hand_frame = n.stringOr("hand_frame", c.hand_frame);
  const std::string inertia = n.stringOr("arm_inertia", "as_described");
  if (inertia != "as_described" && inertia != "nearest_consistent") {
    throw ConfigError(n.where("arm_inertia") +
                      "must be 'as_described' or 'nearest_consistent', not '" + inertia + "'");
  }
  c.nearest_consistent_inertia = inertia == "nearest_consistent";
  c.arm_spacing = nonNegativeOr(n, "arm_spacing", c.arm_spacing);
  c.gravity = n.vectorOr<3>("gravity", c.gravity);
  c.dt = positiveOr(n, "dt", c.dt);
  c.seed = n.unsignedIntegerOr("seed", c.seed);
  c.pad_mode = readPadMode(n, c.pad_mode);
  c.pad_size = n.vectorOr<3>("pad_size", c.pad_size);
  c.pad_mass = positiveOr(n, "pad_mass", c.pad_mass);
  c.floor_enabled = n.booleanOr("floor", c.floor_enabled);
  c.remote_script = pathOr(n, "remote_script", c.remote_script);
  c.local_script = pathOr(n, "local_script", c.local_script);
}

}  // namespace

ConfigNode loadSimSection(const std::string& path) {
  const ConfigNode root = ConfigNode::loadFile(path);
  if (!root.has("sim")) return root;
  root.rejectUnknownKeys({"sim"});
  return root.child("sim");
}

sim::SimConfig readSimConfig(const ConfigNode& n) {
  if (!n.raw().IsMap()) throw ConfigError(n.where() + "expected a mapping of simulation settings");
  n.rejectUnknownKeys({"urdf",        "hand_frame", "arm_inertia", "arm_spacing", "gravity",
                       "dt",          "seed",       "pad_mode",    "pad_size",    "pad_mass",
                       "arms",        "plant",      "stepper",     "contact",     "box",
                       "table",       "floor",      "mismatch",    "haptic",      "remote_script",
                       "local_script"});
  sim::SimConfig c;
  readWorld(n, c);
  if (n.has("arms")) readArms(n.child("arms"), c);
  if (n.has("plant")) readPlant(n.child("plant"), c.plant);
  if (n.has("stepper")) readStepper(n.child("stepper"), c.stepper);
  if (n.has("contact")) readContact(n.child("contact"), c.contact);
  if (n.has("box")) readBox(n.child("box"), c);
  if (n.has("table")) readTable(n.child("table"), c.table);
  if (n.has("mismatch")) readMismatch(n.child("mismatch"), c.mismatch);
  if (n.has("haptic")) readHaptic(n.child("haptic"), c.dt, c.haptic);
  return c;
}

sim::SimConfig loadSimConfig(const std::string& path) {
  return readSimConfig(loadSimSection(path));
}

}  // namespace bimanual::firmware
