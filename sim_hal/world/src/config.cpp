// config/sim.yaml reader: every key optional over the defaults, unknown keys rejected, every
// error names the file and the key.
#include "bimanual/sim_hal/world/config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <set>

namespace bimanual::sim {
namespace {

struct Reader {
  std::string file;
  std::string error;

  bool fail(const std::string& key, const std::string& what) {
    if (error.empty()) error = file + ": key '" + key + "': " + what;
    return false;
  }
  bool known(const YAML::Node& n, const std::string& where, std::set<std::string> keys) {
    if (!n.IsMap()) return fail(where, "must be a map");
    for (const auto& kv : n) {
      const auto k = kv.first.as<std::string>();
      if (!keys.count(k)) return fail(where.empty() ? k : where + "." + k, "unknown key");
    }
    return true;
  }
  bool num(const YAML::Node& n, const std::string& key, double& out) {
    if (!n) return true;
    try {
      const double v = n.as<double>();
      if (!std::isfinite(v)) return fail(key, "must be a finite number");
      out = v;
      return true;
    } catch (const YAML::Exception&) {
      return fail(key, "must be a number");
    }
  }
  bool positive(const YAML::Node& n, const std::string& key, double& out) {
    if (!num(n, key, out)) return false;
    return out > 0.0 || fail(key, "must be > 0");
  }
  bool nonneg(const YAML::Node& n, const std::string& key, double& out) {
    if (!num(n, key, out)) return false;
    return out >= 0.0 || fail(key, "must be >= 0");
  }
  bool flag(const YAML::Node& n, const std::string& key, bool& out) {
    if (!n) return true;
    try {
      out = n.as<bool>();
      return true;
    } catch (const YAML::Exception&) {
      return fail(key, "must be true or false");
    }
  }
  bool text(const YAML::Node& n, const std::string& key, std::string& out) {
    if (!n) return true;
    if (!n.IsScalar()) return fail(key, "must be a string");
    out = n.as<std::string>();
    return true;
  }
  template <int K>
  bool vec(const YAML::Node& n, const std::string& key, Eigen::Matrix<double, K, 1>& out) {
    if (!n) return true;
    if (!n.IsSequence() || n.size() != static_cast<std::size_t>(K))
      return fail(key, "must be a list of " + std::to_string(K) + " numbers");
    for (int i = 0; i < K; ++i) {
      if (!num(n[static_cast<std::size_t>(i)], key + "[" + std::to_string(i) + "]", out(i)))
        return false;
    }
    return true;
  }
};

std::string resolve(const std::string& p, const std::string& share) {
  if (p.empty() || std::filesystem::path(p).is_absolute()) return p;
  return (std::filesystem::path(share) / p).string();
}

bool readArm(Reader& r, const YAML::Node& n, const std::string& key, ArmSimConfig& a) {
  if (!n) return true;
  if (!r.known(n, key, {"compensates_gravity", "q_init", "noise"})) return false;
  if (!r.flag(n["compensates_gravity"], key + ".compensates_gravity", a.compensates_gravity))
    return false;
  if (!r.vec<hal::kArmJoints>(n["q_init"], key + ".q_init", a.q_init)) return false;
  const YAML::Node z = n["noise"];
  if (z) {
    const std::string k = key + ".noise";
    if (!r.known(z, k, {"q", "dq", "tau", "force", "torque"})) return false;
    if (!r.nonneg(z["q"], k + ".q", a.noise.q) || !r.nonneg(z["dq"], k + ".dq", a.noise.dq) ||
        !r.nonneg(z["tau"], k + ".tau", a.noise.tau) ||
        !r.nonneg(z["force"], k + ".force", a.noise.force) ||
        !r.nonneg(z["torque"], k + ".torque", a.noise.torque))
      return false;
  }
  return true;
}

bool readAll(Reader& r, const YAML::Node& s, const std::string& share, SimConfig& c) {
  if (!r.known(s, "", {"urdf",  "hand_frame", "arm_spacing", "gravity",       "dt",
                       "seed",  "pad_mode",   "pad_size",    "pad_mass",      "arms",
                       "plant", "stepper",    "contact",     "box",           "table",
                       "floor", "mismatch",   "haptic",      "remote_script", "local_script"}))
    return false;
  if (!r.text(s["urdf"], "urdf", c.urdf_path) ||
      !r.text(s["hand_frame"], "hand_frame", c.hand_frame) ||
      !r.nonneg(s["arm_spacing"], "arm_spacing", c.arm_spacing) ||
      !r.vec<3>(s["gravity"], "gravity", c.gravity) || !r.positive(s["dt"], "dt", c.dt) ||
      !r.vec<3>(s["pad_size"], "pad_size", c.pad_size) ||
      !r.positive(s["pad_mass"], "pad_mass", c.pad_mass) ||
      !r.flag(s["floor"], "floor", c.floor_enabled) ||
      !r.text(s["remote_script"], "remote_script", c.remote_script) ||
      !r.text(s["local_script"], "local_script", c.local_script))
    return false;
  if (s["seed"]) {
    try {
      c.seed = s["seed"].as<std::uint64_t>();
    } catch (const YAML::Exception&) {
      return r.fail("seed", "must be a non-negative integer");
    }
  }
  if (s["pad_mode"]) {
    const auto m = s["pad_mode"].as<std::string>();
    if (m == "arms")
      c.pad_mode = PadMode::kArms;
    else if (m == "free_pads")
      c.pad_mode = PadMode::kFreePads;
    else
      return r.fail("pad_mode", "must be 'arms' or 'free_pads'");
  }
  if (const YAML::Node a = s["arms"]) {
    if (!r.known(a, "arms", {"left", "right"})) return false;
    if (!readArm(r, a["left"], "arms.left", c.arms[0]) ||
        !readArm(r, a["right"], "arms.right", c.arms[1]))
      return false;
  }
  if (const YAML::Node p = s["plant"]) {
    if (!r.known(p, "plant", {"armature", "viscous", "coulomb"})) return false;
    if (!r.vec<hal::kArmJoints>(p["armature"], "plant.armature", c.plant.armature) ||
        !r.vec<hal::kArmJoints>(p["viscous"], "plant.viscous", c.plant.viscous) ||
        !r.vec<hal::kArmJoints>(p["coulomb"], "plant.coulomb", c.plant.coulomb))
      return false;
    if ((c.plant.armature.array() < 0).any()) return r.fail("plant.armature", "must be >= 0");
  }
  if (const YAML::Node n = s["stepper"]) {
    if (!r.known(n, "stepper", {"method", "iterations"})) return false;
    std::string method = c.stepper.method == Stepper::kQuick ? "quick" : "direct";
    if (!r.text(n["method"], "stepper.method", method)) return false;
    if (method != "direct" && method != "quick") {
      return r.fail("stepper.method", "must be 'direct' (dWorldStep) or 'quick' (dWorldQuickStep)");
    }
    c.stepper.method = method == "quick" ? Stepper::kQuick : Stepper::kDirect;
    if (n["iterations"]) {
      c.stepper.iterations = n["iterations"].as<int>();
      if (c.stepper.iterations < 1 || c.stepper.iterations > 1000)
        return r.fail("stepper.iterations", "must be within 1..1000");
    }
  }
  if (const YAML::Node n = s["contact"]) {
    if (!r.known(n, "contact", {"soft_erp", "soft_cfm", "max_contacts_per_pair"})) return false;
    if (!r.positive(n["soft_erp"], "contact.soft_erp", c.contact.soft_erp) ||
        !r.nonneg(n["soft_cfm"], "contact.soft_cfm", c.contact.soft_cfm))
      return false;
    if (n["max_contacts_per_pair"]) {
      c.contact.max_contacts_per_pair = n["max_contacts_per_pair"].as<int>();
      if (c.contact.max_contacts_per_pair < 1 || c.contact.max_contacts_per_pair > 8)
        return r.fail("contact.max_contacts_per_pair", "must be within 1..8");
    }
  }
  if (const YAML::Node b = s["box"]) {
    if (!r.known(b, "box", {"enabled", "size", "mass", "com_offset", "mu", "position", "yaw"}))
      return false;
    if (!r.flag(b["enabled"], "box.enabled", c.box_enabled) ||
        !r.vec<3>(b["size"], "box.size", c.box.size) ||
        !r.positive(b["mass"], "box.mass", c.box.mass) ||
        !r.vec<3>(b["com_offset"], "box.com_offset", c.box.com_offset) ||
        !r.nonneg(b["mu"], "box.mu", c.box.mu) ||
        !r.vec<3>(b["position"], "box.position", c.box.position) ||
        !r.num(b["yaw"], "box.yaw", c.box.yaw))
      return false;
    if ((c.box.size.array() <= 0).any()) return r.fail("box.size", "must be positive");
  }
  if (const YAML::Node t = s["table"]) {
    if (!r.known(t, "table", {"enabled", "size", "top_centre", "mu"})) return false;
    if (!r.flag(t["enabled"], "table.enabled", c.table.enabled) ||
        !r.vec<3>(t["size"], "table.size", c.table.size) ||
        !r.vec<3>(t["top_centre"], "table.top_centre", c.table.top_centre) ||
        !r.nonneg(t["mu"], "table.mu", c.table.mu))
      return false;
  }
  if (const YAML::Node m = s["mismatch"]) {
    if (!r.known(m, "mismatch", {"enabled", "mass_fraction", "com_fraction"})) return false;
    if (!r.flag(m["enabled"], "mismatch.enabled", c.mismatch.enabled) ||
        !r.nonneg(m["mass_fraction"], "mismatch.mass_fraction", c.mismatch.mass_fraction) ||
        !r.nonneg(m["com_fraction"], "mismatch.com_fraction", c.mismatch.com_fraction))
      return false;
    if (c.mismatch.mass_fraction >= 1.0) return r.fail("mismatch.mass_fraction", "must be < 1");
  }
  if (const YAML::Node h = s["haptic"]) {
    HapticSimConfig& d = c.haptic;
    if (!r.known(h, "haptic",
                 {"mass", "damping", "inertia", "angular_damping", "hand_stiffness", "hand_damping",
                  "hand_rot_stiffness", "hand_rot_damping", "wall_stiffness", "command_delay",
                  "feedback_delay", "limits"}))
      return false;
    if (!r.positive(h["mass"], "haptic.mass", d.mass) ||
        !r.nonneg(h["damping"], "haptic.damping", d.damping) ||
        !r.positive(h["inertia"], "haptic.inertia", d.inertia) ||
        !r.nonneg(h["angular_damping"], "haptic.angular_damping", d.angular_damping) ||
        !r.nonneg(h["hand_stiffness"], "haptic.hand_stiffness", d.hand_stiffness) ||
        !r.nonneg(h["hand_damping"], "haptic.hand_damping", d.hand_damping) ||
        !r.nonneg(h["hand_rot_stiffness"], "haptic.hand_rot_stiffness", d.hand_rot_stiffness) ||
        !r.nonneg(h["hand_rot_damping"], "haptic.hand_rot_damping", d.hand_rot_damping) ||
        !r.nonneg(h["wall_stiffness"], "haptic.wall_stiffness", d.wall_stiffness) ||
        !r.nonneg(h["command_delay"], "haptic.command_delay", d.command_delay) ||
        !r.nonneg(h["feedback_delay"], "haptic.feedback_delay", d.feedback_delay))
      return false;
    if (const std::string e = hapticDelayError(d, c.dt); !e.empty()) {
      return r.fail("haptic.command_delay/feedback_delay", e);
    }
    if (const YAML::Node l = h["limits"]) {
      if (!r.known(l, "haptic.limits",
                   {"max_force", "max_torque", "max_gripper_force", "workspace_radius"}))
        return false;
      if (!r.positive(l["max_force"], "haptic.limits.max_force", d.limits.max_force) ||
          !r.positive(l["max_torque"], "haptic.limits.max_torque", d.limits.max_torque) ||
          !r.positive(l["max_gripper_force"], "haptic.limits.max_gripper_force",
                      d.limits.max_gripper_force) ||
          !r.positive(l["workspace_radius"], "haptic.limits.workspace_radius",
                      d.limits.workspace_radius))
        return false;
    }
  }
  c.urdf_path = resolve(c.urdf_path, share);
  c.remote_script = resolve(c.remote_script, share);
  c.local_script = resolve(c.local_script, share);
  return true;
}

}  // namespace

std::string hapticDelayError(const HapticSimConfig& haptic, double dt) {
  const double max_delay = kMaxHapticDelaySteps * dt;
  if (haptic.command_delay > max_delay + 1e-12 || haptic.feedback_delay > max_delay + 1e-12) {
    return "at most " + std::to_string(max_delay) + " s (" + std::to_string(kMaxHapticDelaySteps) +
           " steps of dt)";
  }
  return "";
}

SimConfigResult loadSimConfig(const std::string& path, const std::string& share_dir) {
  SimConfigResult out;
  out.config.urdf_path = "robots/panda/panda.urdf";
  Reader r{path, {}};
  try {
    const YAML::Node root = YAML::LoadFile(path);
    const YAML::Node s = root["sim"] ? root["sim"] : root;
    readAll(r, s, share_dir, out.config);
  } catch (const YAML::Exception& e) {
    r.error = path + ": " + e.what();
  }
  out.error = r.error;
  return out;
}

}  // namespace bimanual::sim
