#include "bimanual/host_tools/console/scene.hpp"

#include <Eigen/Geometry>
#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <vector>

#include "bimanual/control/model/algorithms.hpp"
#include "bimanual/firmware/remote/remote_haptic.hpp"
#include "bimanual/firmware/run/sim_backend.hpp"

namespace bimanual::console {
namespace {

using nlohmann::json;
constexpr std::size_t kKeptEvents = 8;

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json pose(const SE3& X) {
  const Eigen::Quaterniond q(X.R);
  return json::array({X.p.x(), X.p.y(), X.p.z(), q.w(), q.x(), q.y(), q.z()});
}

json pose(const double* p, const double* q) {
  return json::array({p[0], p[1], p[2], q[0], q[1], q[2], q[3]});
}

template <std::size_t N>
json list(const double (&a)[N]) {
  json out = json::array();
  for (const double v : a) out.push_back(v);
  return out;
}

json box(const Eigen::Vector3d& size, const Eigen::Vector3d& centre, double yaw) {
  return json{{"size", vec(size)}, {"centre", vec(centre)}, {"yaw", yaw}};
}

// One arm at its measured joint angles; X_W_C: the hand (contact) frame.
json armFrame(const model::ArmModel& m, int hand_frame, const bimanual_msgs_msg_dds__ArmState_& a,
              SE3& X_W_C) {
  model::ArmData d;
  hal::JointVector q;
  for (int j = 0; j < hal::kArmJoints; ++j) q(j) = a.q[j];
  model::forwardKinematics(m, d, q);
  json joints = json::array();
  for (const SE3& X : d.X_W_joint) joints.push_back(pose(X));
  X_W_C = model::framePose(m, d, hand_frame);
  return json{{"joints", joints},
              {"hand", pose(X_W_C)},
              // Measured: what the joint delivers (the command plus the gravity a compensating
              // backend adds), the torque the limits are on.
              {"tau", list(a.tau_measured)},
              {"tau_commanded", list(a.tau_commanded)},
              {"tau_limit", list(a.tau_limit)},
              {"clamp_mask", a.clamp_mask},
              {"hand_commanded", pose(a.position_hand_commanded_W, a.orientation_hand_commanded_W)},
              {"hand_adapted", pose(a.position_hand_adapted_W, a.orientation_hand_adapted_W)}};
}

// Each pad's contact force in W, drawn as an arrow at the pad: the wrench is in the hand's
// contact frame C, [torque; force].
json contact(const SE3& X_W_C, const double (&w_C)[6]) {
  const Eigen::Vector3d f_C(w_C[3], w_C[4], w_C[5]);
  return json{{"at", vec(X_W_C.p)}, {"force_W", vec(X_W_C.R * f_C)}};
}

const char* commandModeName(op::CommandMode m) {
  return m == op::CommandMode::kPose ? "pose" : "twist";
}

// The operator mapping of each device (eq. 6), so that the page turns its handle, dragged in W,
// into the device frame D the way the controller turns D back into W.
json devices(const op::OperatorConfig& op, const firmware::RemoteHapticConfig& remote) {
  json out = json::array();
  for (const op::DeviceMapping& d : op.device) {
    const Eigen::Quaterniond q(d.R_W_base);
    out.push_back({{"R_W_D", json::array({q.w(), q.x(), q.y(), q.z()})},
                   {"nominal_D", pose(d.X_base_nominal)},
                   {"rotation", commandModeName(d.rotation)},
                   {"translation", commandModeName(d.translation)},
                   {"rate_linear", d.rate_linear},
                   {"rate_angular", d.rate_angular},
                   {"scale_linear", d.scale_linear},
                   {"scale_angular", d.scale_angular}});
  }
  return {{"mapping", out},
          {"bimanual_device", op.bimanual_device},
          {"workspace_radius", remote.limits.workspace_radius},
          {"max_force", remote.limits.max_force},
          {"max_age", remote.max_age}};
}

// Each device's modes now, as the page shows and toggles them.
json commandModes(const std::uint8_t (&bits)[2]) {
  json out = json::array();
  for (const std::uint8_t b : bits) {
    out.push_back({{"rotation", (b & firmware::kRotationTwist) != 0 ? "twist" : "pose"},
                   {"translation", (b & firmware::kTranslationTwist) != 0 ? "twist" : "pose"}});
  }
  return out;
}

const char* linkName(std::uint8_t link) {
  return firmware::toString(static_cast<firmware::RemoteLink>(link <= 3 ? link : 0));
}

// The force the controller renders on each remote handle, in W (drawn at the handle).
json feedback(const Snapshot& s, const op::OperatorConfig& op) {
  json out = json::array();
  for (std::size_t h = 0; h < 2; ++h) {
    if (!s.have_feedback[h]) {
      out.push_back(nullptr);
      continue;
    }
    const auto& f = s.feedback[h];
    const Matrix3& R = op.device[h].R_W_base;
    out.push_back(
        {{"link", linkName(f.link)},
         {"enabled", f.enabled},
         {"force_W", vec(R * Eigen::Vector3d(f.force_D[0], f.force_D[1], f.force_D[2]))},
         {"torque_W", vec(R * Eigen::Vector3d(f.torque_D[0], f.torque_D[1], f.torque_D[2]))},
         {"state_seq", f.state_seq},
         {"link_losses", f.link_losses},
         {"states_refused", f.states_refused}});
  }
  return out;
}

}  // namespace

void Snapshot::addEvent(const bimanual_msgs_msg_dds__Event_& e) {
  const std::string text(e.text, strnlen(e.text, sizeof e.text));
  const std::string line =
      std::string(modeName(e.from_mode)) + " -> " + modeName(e.to_mode) + ": " + text;
  events.push_back(line);
  if (events.size() > kKeptEvents) events.pop_front();
  if (e.severity == 2) {
    faults.push_back(text);
    if (faults.size() > kKeptEvents) faults.pop_front();
  }
  if (e.from_mode == static_cast<std::uint8_t>(Mode::kFault) &&
      e.to_mode != static_cast<std::uint8_t>(Mode::kFault)) {
    faults.clear();
  }
}

Scene::Scene(const firmware::Scenario& scenario)
    : scenario_(scenario),
      arms_{firmware::loadArmModel(scenario.system.robot, scenario.system.robot.X_W_base_left),
            firmware::loadArmModel(scenario.system.robot, scenario.system.robot.X_W_base_right)} {
  hand_frame_ = arms_[0].frameIndex(scenario.system.robot.hand_frame);
  if (hand_frame_ < 0) {
    throw std::runtime_error("console: the arm model has no hand frame '" +
                             scenario.system.robot.hand_frame + "'");
  }
}

std::string Scene::sceneJson() const {
  const sim::SimConfig& sim = scenario_.sim;
  json fixtures = json::array();
  for (const auto& f : sim.fixtures) fixtures.push_back(box(f.size, f.position, f.yaw));
  json boxes = json::array({box(sim.box.size, sim.box.position, sim.box.yaw)});
  for (const auto& b : sim.extra_boxes) boxes.push_back(box(b.size, b.position, b.yaw));
  json s{
      {"type", "scene"},
      {"scenario", scenario_.name},
      {"joints", hal::kArmJoints},
      {"bases", json::array({pose(arms_[0].X_W_base), pose(arms_[1].X_W_base)})},
      // The actuator limits (the URDF's effort); the configured limit comes with each frame.
      {"tau_actuator",
       std::vector<double>(arms_[0].tau_max.data(), arms_[0].tau_max.data() + hal::kArmJoints)},
      // SEIKO's limit on each joint as a fraction of the frame's tau_limit: left 0-6, right 7-13.
      {"torque_limit_ratio", std::vector<double>(scenario_.system.seiko.torque_limit_ratio.data(),
                                                 scenario_.system.seiko.torque_limit_ratio.data() +
                                                     hal::kArmCount * hal::kArmJoints)},
      {"pad_size", vec(sim.pad_size)},
      {"object_size", vec(scenario_.object.size)},
      {"boxes", boxes},
      {"fixtures", fixtures},
      {"floor", sim.floor_enabled},
      {"devices", devices(scenario_.system.op, scenario_.system.remote)}};
  if (sim.table.enabled) {
    const Eigen::Vector3d c =
        sim.table.top_centre - Eigen::Vector3d(0, 0, 0.5 * sim.table.size.z());
    s["table"] = box(sim.table.size, c, 0.0);
  }
  return s.dump();
}

std::string Scene::frameJson(const Snapshot& s, const std::string& bridge_json) const {
  json f{{"type", "frame"}};
  json arms = json::array();
  std::array<SE3, 2> X_W_C;
  for (int i = 0; i < 2; ++i) {
    if (!s.have_arm[static_cast<std::size_t>(i)]) continue;
    const auto& a = s.arm[static_cast<std::size_t>(i)];
    json arm = armFrame(arms_[static_cast<std::size_t>(i)], hand_frame_, a,
                        X_W_C[static_cast<std::size_t>(i)]);
    arm["index"] = i;
    f["cycle"] = a.cycle;
    f["mode"] = modeName(a.mode);
    arms.push_back(arm);
  }
  f["arms"] = arms;
  if (s.have_object) {
    const auto& o = s.object;
    f["object"] = {{"commanded", pose(o.position_commanded_W, o.orientation_commanded_W)},
                   {"adapted", pose(o.position_adapted_W, o.orientation_adapted_W)},
                   {"measured", pose(o.position_measured_W, o.orientation_measured_W)},
                   {"command_modes", commandModes(o.command_modes)},
                   {"mu", o.friction_mu}};
    if (s.have_arm[0] && s.have_arm[1]) {
      f["contacts"] =
          json::array({contact(X_W_C[0], o.wrench_left_C), contact(X_W_C[1], o.wrench_right_C)});
    }
  }
  if (s.have_seiko) {
    f["seiko"] = {{"solve_time_us", s.seiko.solve_time_us},
                  {"iterations", s.seiko.iterations},
                  {"active_constraints", s.seiko.active_constraints},
                  {"equilibrium_residual", s.seiko.equilibrium_residual},
                  {"status", s.seiko.status},
                  {"consecutive_failures", s.seiko.consecutive_failures}};
  }
  if (s.have_loop) {
    f["loop"] = {{"cycle_time_us", s.loop.cycle_time_us},
                 {"cycle_time_max_us", s.loop.cycle_time_max_us},
                 {"overruns", s.loop.overruns},
                 {"commands_accepted", s.loop.commands_accepted},
                 {"commands_rejected", s.loop.commands_rejected}};
  }
  if (s.have_feedback[0] || s.have_feedback[1]) f["devices"] = feedback(s, scenario_.system.op);
  f["faults"] = s.faults;
  f["events"] = s.events;
  f["bridge"] = json::parse(bridge_json);
  return f.dump();
}

}  // namespace bimanual::console
