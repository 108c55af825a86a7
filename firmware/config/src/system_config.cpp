#include "bimanual/firmware/config/system_config.hpp"

#include <cmath>
#include <filesystem>

namespace bimanual::firmware {
namespace {

constexpr double kInf = ConfigNode::kInf;

void readWeights(const ConfigNode& n, seiko::SeikoWeights& w) {
  n.rejectUnknownKeys({"dq_regularisation_rate", "dlambda_regularisation", "posture",
                       "hand_orientation", "hand_position", "torque", "wrench_target",
                       "torque_excess", "contact_excess"});
  w.dq_regularisation_rate =
      n.numberOr("dq_regularisation_rate", w.dq_regularisation_rate, 0, kInf);
  w.dlambda_regularisation =
      n.numberOr("dlambda_regularisation", w.dlambda_regularisation, 0, kInf);
  w.posture = n.numberOr("posture", w.posture, 0, kInf);
  w.hand_orientation = n.numberOr("hand_orientation", w.hand_orientation, 0, kInf);
  w.hand_position = n.numberOr("hand_position", w.hand_position, 0, kInf);
  w.torque = n.numberOr("torque", w.torque, 0, kInf);
  w.wrench_target = n.numberOr("wrench_target", w.wrench_target, 0, kInf);
  w.torque_excess = n.numberOr("torque_excess", w.torque_excess, 0, kInf);
  w.contact_excess = n.numberOr("contact_excess", w.contact_excess, 0, kInf);
}

void readContact(const ConfigNode& n, seiko::ContactParams& c) {
  n.rejectUnknownKeys(
      {"mu", "half_x", "half_y", "f_min", "f_max", "friction_margin", "cop_margin"});
  c.mu = n.numberOr("mu", c.mu, 0.0, 10.0);
  c.half_x = n.numberOr("half_x", c.half_x, 1e-4, 1.0);
  c.half_y = n.numberOr("half_y", c.half_y, 1e-4, 1.0);
  c.f_min = n.numberOr("f_min", c.f_min, 0.0, kInf);
  c.f_max = n.numberOr("f_max", c.f_max, c.f_min, kInf);
  c.friction_margin = n.numberOr("friction_margin", c.friction_margin, 0.0, 0.89);
  c.cop_margin = n.numberOr("cop_margin", c.cop_margin, 0.0, 0.89);
}

void readSaturation(const ConfigNode& n, fic::SaturationParams& p, bool angular) {
  n.rejectUnknownKeys({"f", "d", "d_deg", "zeta"});
  p.f = n.numberOr("f", p.f, 1e-9, kInf);
  if (angular && n.has("d_deg")) {
    p.d = fic::degToRad(n.number("d_deg", 1e-6, 180.0));
  } else {
    p.d = n.numberOr("d", p.d, 1e-9, kInf);
  }
  p.zeta = n.numberOr("zeta", p.zeta, 0.0, 100.0);
}

void readGains(const ConfigNode& n, fic::CartesianGains& g) {
  n.rejectUnknownKeys({"angular", "linear"});
  if (n.has("angular")) readSaturation(n.child("angular"), g.angular, true);
  if (n.has("linear")) readSaturation(n.child("linear"), g.linear, false);
}

}  // namespace

std::string resolvePath(const std::string& file, const std::string& relative) {
  const std::filesystem::path p(relative);
  if (p.is_absolute()) return relative;
  return (std::filesystem::path(file).parent_path() / p).lexically_normal().string();
}

SE3 readPose(const ConfigNode& node) {
  node.rejectUnknownKeys({"position", "rpy"});
  SE3 X;
  X.p = node.vectorOr<3>("position", Vector3::Zero());
  const Vector3 rpy = node.vectorOr<3>("rpy", Vector3::Zero(), -10.0, 10.0);
  X.R = rotationFromRpy(rpy.x(), rpy.y(), rpy.z());
  return X;
}

void readSqpBudget(const ConfigNode& n, seiko::SqpBudget& b) {
  n.rejectUnknownKeys({"max_iterations", "time_budget", "joint_tolerance", "wrench_tolerance"});
  b.max_iterations = static_cast<int>(
      n.integerOr("max_iterations", b.max_iterations, 1, seiko::kMaxSqpIterations));
  b.time_budget = n.numberOr("time_budget", b.time_budget, 0.0, 0.1);
  b.joint_tolerance = n.numberOr("joint_tolerance", b.joint_tolerance, 0.0, 1.0);
  b.wrench_tolerance = n.numberOr("wrench_tolerance", b.wrench_tolerance, 0.0, 100.0);
}

void readSeikoConfig(const ConfigNode& n, seiko::SeikoConfig& c) {
  n.rejectUnknownKeys({"weights", "posture_error_clamp", "orientation_error_clamp",
                       "position_error_clamp", "torque_limit_ratio", "adaptive_joint_bounds",
                       "adaptive_torque_bounds", "warm_start", "active_tolerance", "contact",
                       "object_mass", "closure_error_clamp", "equilibrium_projection",
                       "torque_margin", "sqp", "soft_fallback"});
  if (n.has("weights")) readWeights(n.child("weights"), c.weights);
  c.posture_error_clamp = n.numberOr("posture_error_clamp", c.posture_error_clamp, 0, kInf);
  c.orientation_error_clamp =
      n.numberOr("orientation_error_clamp", c.orientation_error_clamp, 0, kInf);
  c.position_error_clamp = n.numberOr("position_error_clamp", c.position_error_clamp, 0, kInf);
  c.torque_limit_ratio =
      n.vectorOr<seiko::kJoints>("torque_limit_ratio", c.torque_limit_ratio, 0.05, 1.0);
  c.adaptive_joint_bounds = n.booleanOr("adaptive_joint_bounds", c.adaptive_joint_bounds);
  c.adaptive_torque_bounds = n.booleanOr("adaptive_torque_bounds", c.adaptive_torque_bounds);
  c.warm_start = n.booleanOr("warm_start", c.warm_start);
  c.closure_error_clamp = n.numberOr("closure_error_clamp", c.closure_error_clamp, 0, kInf);
  c.equilibrium_projection = n.booleanOr("equilibrium_projection", c.equilibrium_projection);
  c.soft_fallback = n.booleanOr("soft_fallback", c.soft_fallback);
  c.torque_margin = n.numberOr("torque_margin", c.torque_margin, 0.0, 0.49);
  if (n.has("sqp")) readSqpBudget(n.child("sqp"), c.sqp);
  c.active_tolerance = n.numberOr("active_tolerance", c.active_tolerance, 0, 1);
  if (n.has("contact")) readContact(n.child("contact"), c.object.contact);
  c.object.mass = n.numberOr("object_mass", c.object.mass, 0.0, 100.0);
  if (const seiko::Status s = seiko::validate(c); !s.ok()) {
    throw ConfigError(n.where() + s.reason());
  }
}

void readFicParams(const ConfigNode& n, fic::FicParams& p) {
  n.rejectUnknownKeys({"cartesian", "relative", "joint", "xi", "limits"});
  if (n.has("cartesian")) readGains(n.child("cartesian"), p.cartesian);
  if (n.has("relative")) readGains(n.child("relative"), p.relative);
  if (n.has("joint")) readSaturation(n.child("joint"), p.joint, true);
  p.xi = n.numberOr("xi", p.xi, 0.01, 0.99);
  try {
    fic::validate(p);
  } catch (const std::runtime_error& e) {
    throw ConfigError(n.where() + e.what());  // the file and line of the fic section
  }
}

double readDtauMax(const ConfigNode& fic) {
  if (!fic.has("limits")) return 1000.0;
  const ConfigNode limits = fic.child("limits");
  limits.rejectUnknownKeys({"dtau_max"});
  return limits.numberOr("dtau_max", 1000.0, 1.0, 1e6);
}

namespace {

op::CommandMode readCommandMode(const ConfigNode& n, const std::string& key, op::CommandMode m) {
  const std::string text = n.stringOr(key, m == op::CommandMode::kTwist ? "twist" : "pose");
  if (text != "pose" && text != "twist") {
    throw ConfigError(n.where(key) + "must be 'pose' or 'twist', not '" + text + "'");
  }
  return text == "twist" ? op::CommandMode::kTwist : op::CommandMode::kPose;
}

void readDeviceMapping(const ConfigNode& n, op::DeviceMapping& d) {
  n.rejectUnknownKeys({"translation", "rotation", "scale_linear", "scale_angular", "rate_linear",
                       "rate_angular", "dead_band_linear", "dead_band_angular"});
  d.translation = readCommandMode(n, "translation", d.translation);
  d.rotation = readCommandMode(n, "rotation", d.rotation);
  d.scale_linear = n.numberOr("scale_linear", d.scale_linear, 0.0, 100.0);
  d.scale_angular = n.numberOr("scale_angular", d.scale_angular, 0.0, 100.0);
  d.rate_linear = n.numberOr("rate_linear", d.rate_linear, 0.0, 100.0);
  d.rate_angular = n.numberOr("rate_angular", d.rate_angular, 0.0, 100.0);
  d.dead_band_linear = n.numberOr("dead_band_linear", d.dead_band_linear, 0.0, 0.05);
  d.dead_band_angular = n.numberOr("dead_band_angular", d.dead_band_angular, 0.0, 0.5);
}

void readFeedback(const ConfigNode& n, op::FeedbackConfig& f) {
  n.rejectUnknownKeys({"centring_linear", "centring_angular", "centring_linear_pose",
                       "centring_angular_pose", "damping_linear", "damping_angular", "limit_linear",
                       "limit_angular", "max_force", "max_torque", "max_gripper",
                       "round_trip_delay", "delay_damping_budget_linear",
                       "delay_damping_budget_angular"});
  f.centring_linear = n.numberOr("centring_linear", f.centring_linear, 0.0, 1e4);
  f.centring_angular = n.numberOr("centring_angular", f.centring_angular, 0.0, 100.0);
  f.centring_linear_pose = n.numberOr("centring_linear_pose", f.centring_linear_pose, 0.0, 1e4);
  f.centring_angular_pose =
      n.numberOr("centring_angular_pose", f.centring_angular_pose, 0.0, 100.0);
  f.damping_linear = n.numberOr("damping_linear", f.damping_linear, 0.0, 1e3);
  f.damping_angular = n.numberOr("damping_angular", f.damping_angular, 0.0, 10.0);
  f.limit_linear = n.numberOr("limit_linear", f.limit_linear, 0.0, 1e4);
  f.limit_angular = n.numberOr("limit_angular", f.limit_angular, 0.0, 100.0);
  f.max_force = n.numberOr("max_force", f.max_force, 0.0, 100.0);
  f.max_torque = n.numberOr("max_torque", f.max_torque, 0.0, 10.0);
  f.max_gripper = n.numberOr("max_gripper", f.max_gripper, 0.0, 100.0);
  f.round_trip_delay = n.numberOr("round_trip_delay", f.round_trip_delay, 0.0, 10.0);
  f.delay_damping_budget_linear =
      n.numberOr("delay_damping_budget_linear", f.delay_damping_budget_linear, 1e-6, 1e3);
  f.delay_damping_budget_angular =
      n.numberOr("delay_damping_budget_angular", f.delay_damping_budget_angular, 1e-9, 10.0);
}

}  // namespace

void readOperatorConfig(const ConfigNode& n, op::OperatorConfig& c) {
  n.rejectUnknownKeys({"bimanual_device", "devices", "feedback"});
  c.bimanual_device = n.integerOr("bimanual_device", c.bimanual_device, 0, 1);
  if (n.has("devices")) {
    const ConfigNode devices = n.child("devices");
    devices.rejectUnknownKeys({"left", "right"});
    if (devices.has("left")) readDeviceMapping(devices.child("left"), c.device[0]);
    if (devices.has("right")) readDeviceMapping(devices.child("right"), c.device[1]);
  }
  if (n.has("feedback")) readFeedback(n.child("feedback"), c.feedback);
}

void readRemoteConfig(const ConfigNode& n, RemoteHapticConfig& c) {
  n.rejectUnknownKeys({"max_age", "feedback_every"});
  c.max_age = n.numberOr("max_age", c.max_age, 1e-3, 10.0);
  c.feedback_every = n.integerOr("feedback_every", c.feedback_every, 1, 1000);
}

namespace {

// robot.lumped_joints: {joint: position}, rad (m for a prismatic joint).
std::vector<urdf::LumpedJoint> readLumpedJoints(const ConfigNode& robot) {
  if (!robot.raw()["lumped_joints"].IsMap()) {
    throw ConfigError(
        robot.where("lumped_joints") +
        "expected a mapping of joint name: position (rad, or m for a prismatic joint)");
  }
  const ConfigNode n = robot.child("lumped_joints");
  std::vector<urdf::LumpedJoint> out;
  for (const auto& kv : n.raw()) {
    if (!kv.first.IsScalar()) throw ConfigError(n.where() + "a joint name must be text");
    const std::string name = kv.first.Scalar();
    out.push_back({name, n.number(name, -2.0 * M_PI, 2.0 * M_PI)});
  }
  return out;
}

void readRobot(const ConfigNode& n, const std::string& file, RobotConfig& r) {
  n.rejectUnknownKeys(
      {"urdf", "base_link", "hand_frame", "lumped_joints", "left_base", "right_base", "gravity"});
  (void)n.string("urdf");  // required here
  readRobotDescription(n, file, r);
  if (n.has("left_base")) r.X_W_base_left = readPose(n.child("left_base"));
  if (n.has("right_base")) r.X_W_base_right = readPose(n.child("right_base"));
  r.gravity_W = n.vectorOr<3>("gravity", r.gravity_W, -100.0, 100.0);
}

}  // namespace

void readRobotDescription(const ConfigNode& n, const std::string& file, RobotConfig& r) {
  if (n.has("urdf")) r.urdf_path = resolvePath(file, n.string("urdf"));
  r.base_link = n.stringOr("base_link", r.base_link);
  r.hand_frame = n.stringOr("hand_frame", r.hand_frame);
  if (n.has("lumped_joints")) r.lumped_joints = readLumpedJoints(n);
}

namespace {

void readLoop(const ConfigNode& n, LoopConfig& l) {
  n.rejectUnknownKeys({"period_s", "lock_memory", "fifo_priority", "cpu"});
  l.period = n.numberOr("period_s", l.period, 1e-4, 0.1);
  l.lock_memory = n.booleanOr("lock_memory", l.lock_memory);
  l.fifo_priority = n.integerOr("fifo_priority", l.fifo_priority, 0, 99);
  l.cpu = n.integerOr("cpu", l.cpu, -1, 1023);
}

void readSafety(const ConfigNode& n, SafetyConfig& s) {
  n.rejectUnknownKeys({"stale_cycles", "seiko_failure_cycles", "overrun_cycles",
                       "joint_position_margin", "joint_velocity_ratio", "hold_damping"});
  s.stale_cycles = n.integerOr("stale_cycles", s.stale_cycles, 1, 3);
  s.seiko_failure_cycles = n.integerOr("seiko_failure_cycles", s.seiko_failure_cycles, 1, 100000);
  s.overrun_cycles = n.integerOr("overrun_cycles", s.overrun_cycles, 1, 100000);
  s.joint_position_margin = n.numberOr("joint_position_margin", s.joint_position_margin, 0, 0.5);
  s.joint_velocity_ratio = n.numberOr("joint_velocity_ratio", s.joint_velocity_ratio, 1.0, 10.0);
  s.hold_damping = n.vectorOr<hal::kArmJoints>("hold_damping", s.hold_damping, 0.0, 1000.0);
}

// security: {directory: DIR}; an empty or absent directory is the unsecured default.
std::string readSecurity(const ConfigNode& root, const std::string& path) {
  if (!root.has("security")) return {};
  const ConfigNode s = root.child("security");
  s.rejectUnknownKeys({"directory"});
  const std::string dir = s.stringOr("directory", "");
  return dir.empty() ? dir : resolvePath(path, dir);
}

}  // namespace

std::string loadSecurityDirectory(const std::string& path) {
  return readSecurity(ConfigNode::loadFile(path), path);
}

SystemConfig loadSystemConfig(const std::string& path) {
  SystemConfig c;
  c.source = path;
  const ConfigNode root = ConfigNode::loadFile(path);
  root.rejectUnknownKeys({"robot", "loop", "safety", "parts", "security"});
  readRobot(root.child("robot"), path, c.robot);
  if (root.has("loop")) readLoop(root.child("loop"), c.loop);
  if (root.has("safety")) readSafety(root.child("safety"), c.safety);
  const ConfigNode parts = root.child("parts");
  parts.rejectUnknownKeys({"seiko", "fic", "operator", "sim", "dds"});
  const std::string seiko_path = resolvePath(path, parts.string("seiko"));
  const ConfigNode seiko = ConfigNode::loadFile(seiko_path);
  readSeikoConfig(seiko.child("seiko"), c.seiko);
  c.seiko.dt = c.loop.period;
  const std::string fic_path = resolvePath(path, parts.string("fic"));
  const ConfigNode fic = ConfigNode::loadFile(fic_path).child("fic");
  readFicParams(fic, c.fic);
  c.dtau_max = readDtauMax(fic);
  c.op.dt = c.loop.period;
  if (parts.has("operator")) {
    const std::string op_path = resolvePath(path, parts.string("operator"));
    const ConfigNode op_file = ConfigNode::loadFile(op_path);
    readOperatorConfig(op_file.child("operator"), c.op);
    if (op_file.has("remote_devices")) readRemoteConfig(op_file.child("remote_devices"), c.remote);
  }
  c.sim_config_path = resolvePath(path, parts.string("sim"));
  c.dds_config_path = resolvePath(path, parts.stringOr("dds", "cyclonedds-loopback.xml"));
  c.security_directory = readSecurity(root, path);
  return c;
}

}  // namespace bimanual::firmware
