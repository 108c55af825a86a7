#include "can_ode_plant.hpp"

#include <poll.h>
#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <stdexcept>

#include "bimanual/control/model/model.hpp"
#include "bimanual/firmware/config/scenario.hpp"
#include "bimanual/firmware/run/run.hpp"
#include "bimanual/firmware/run/sim_backend.hpp"
#include "bimanual/hal/can/device/device.hpp"
#include "bimanual/hal/can/transport/socketcan_hub.hpp"
#include "bimanual/hal/clock.hpp"

namespace bimanual::host {
namespace {

namespace can = hal::can;
namespace bf = firmware;

constexpr std::array<std::uint8_t, 2> kNodes = {1, 2};  // left, right (as bimanual_fw)

double nowS() { return 1e-9 * static_cast<double>(bimanual::hal::monotonicNs()); }

double clampAbs(double v, double lim) { return std::clamp(v, -lim, lim); }

// One simulated arm behind the drive protocol. The drive does not compensate gravity: torque mode
// applies the command as is (SimArm built with compensates_gravity = false). Idle (brakes) and
// the drive-side damped hold keep the arm up with the nominal model's G(q) plus joint damping.
class SimArmPlant final : public can::ArmPlant {
 public:
  SimArmPlant(sim::SimWorld& world, sim::SimArm& arm, int index)
      : world_(world), arm_(arm), index_(index) {}

  void step(const can::ArmCommandMsg& cmd, double /*dt*/) noexcept override {
    hal::ArmCommand c;
    if (cmd.mode == can::ArmCommandMode::kTorque) {
      for (int j = 0; j < hal::kArmJoints; ++j) c.tau_d(j) = cmd.tau[static_cast<std::size_t>(j)];
      mode_ = can::ArmDeviceMode::kTorque;
    } else {
      const sim::ArmTruth& t = world_.armTruth(index_);
      hal::JointVector G;
      model::gravity(world_.nominalModel(index_), data_, t.q, G);
      constexpr double kDamping[hal::kArmJoints] = {20.0, 20.0, 20.0, 20.0,
                                                    5.0,  5.0,  5.0};  // N*m*s/rad
      for (int j = 0; j < hal::kArmJoints; ++j) c.tau_d(j) = G(j) - kDamping[j] * t.dq(j);
      mode_ = cmd.mode == can::ArmCommandMode::kHold ? can::ArmDeviceMode::kHold
                                                     : can::ArmDeviceMode::kIdle;
    }
    (void)arm_.write(c);
  }

  void measure(can::ArmStateKinematicsMsg& kin,
               can::ArmStateDynamicsMsg& dyn) const noexcept override {
    hal::ArmState s;
    const bool ok = arm_.read(s).ok() && s.q.allFinite() && s.dq.allFinite() &&
                    s.tau_J.allFinite() && s.F_ext_hand.allFinite();
    kin.mode = dyn.mode = ok ? mode_ : can::ArmDeviceMode::kFault;
    dyn.status = ok ? 0 : can::kArmStatusFault;
    if (!ok) return;  // zeros: in range, and the fault bit says why
    for (std::size_t j = 0; j < kin.q.size(); ++j) {
      const int i = static_cast<int>(j);
      kin.q[j] = clampAbs(s.q(i), can::range::kJointPosition);
      kin.dq[j] = clampAbs(s.dq(i), can::range::kJointVelocity);
      dyn.tau_J[j] = clampAbs(s.tau_J(i), can::range::kJointTorque);
    }
    for (std::size_t k = 0; k < 3; ++k) {
      dyn.wrench_F[k] = clampAbs(s.F_ext_hand(static_cast<int>(k)), can::range::kWrenchTorque);
      dyn.wrench_F[3 + k] =
          clampAbs(s.F_ext_hand(static_cast<int>(3 + k)), can::range::kWrenchForce);
    }
    if (s.tau_saturated_mask != 0) dyn.status |= can::kArmStatusTorqueClamped;
  }

 private:
  sim::SimWorld& world_;
  sim::SimArm& arm_;
  int index_;
  mutable model::ArmData data_;
  can::ArmDeviceMode mode_ = can::ArmDeviceMode::kIdle;
};

// One simulated Sigma.7 (held by the scenario's scripted remote operator) behind the protocol.
class SimHapticPlant final : public can::HapticPlant {
 public:
  explicit SimHapticPlant(sim::SimHaptic& haptic) : haptic_(haptic) {}

  void step(const can::HapticCommandMsg& cmd, double /*dt*/) noexcept override {
    hal::HapticCommand c;
    c.enable = cmd.mode == can::HapticCommandMode::kForce;
    c.brake = cmd.mode == can::HapticCommandMode::kBrake;
    for (int i = 0; i < 3; ++i) {
      c.force(i) = cmd.force[static_cast<std::size_t>(i)];
      c.torque(i) = cmd.torque[static_cast<std::size_t>(i)];
    }
    c.gripper_force = cmd.gripper_force;
    (void)haptic_.write(c);  // saturates to the limits; read() reports it
  }

  void measure(can::HapticStateMsg& m) const noexcept override {
    hal::HapticState s;
    if (!haptic_.read(s).ok()) {
      m.mode = can::HapticDeviceMode::kFault;
      m.status = can::kHapticStatusFault;
      return;
    }
    switch (s.mode) {
      case hal::HapticMode::kForce:
        m.mode = can::HapticDeviceMode::kForce;
        break;
      case hal::HapticMode::kBrake:
        m.mode = can::HapticDeviceMode::kBrake;
        break;
      default:
        m.mode = can::HapticDeviceMode::kIdle;
    }
    Eigen::Quaterniond q(s.rotation);
    q.normalize();
    if (q.w() < 0.0) q.coeffs() = -q.coeffs();
    m.quaternion = {q.w(), q.x(), q.y(), q.z()};
    for (std::size_t i = 0; i < 3; ++i) {
      const int k = static_cast<int>(i);
      m.position[i] = clampAbs(s.position(k), can::range::kHapticPosition);
      m.linear_velocity[i] = clampAbs(s.linear_velocity(k), can::range::kHapticLinVel);
      m.angular_velocity[i] = clampAbs(s.angular_velocity(k), can::range::kHapticAngVel);
    }
    m.gripper_angle = clampAbs(s.gripper_angle, can::range::kGripperAngle);
    m.gripper_velocity = clampAbs(s.gripper_angular_velocity, can::range::kGripperVel);
    m.buttons = static_cast<std::uint16_t>(s.buttons & 0xFFu);
    m.status = s.saturated ? can::kHapticStatusForceClamped : 0;
  }

 private:
  sim::SimHaptic& haptic_;
};

void writeSummary(const std::string& path, const bf::Scenario& scenario, const sim::SimWorld& w,
                  const bf::ObjectWatch& watch, std::uint64_t steps, std::uint64_t early_steps,
                  const std::array<const can::DeviceCounters*, 4>& counters) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw std::runtime_error("cannot write " + path);
  const Vector3 p = w.boxComPosition();
  std::fprintf(f, "{\n  \"scenario\": \"%s\",\n  \"world_steps\": %llu,\n", scenario.name.c_str(),
               static_cast<unsigned long long>(steps));
  std::fprintf(f, "  \"early_steps\": %llu,\n", static_cast<unsigned long long>(early_steps));
  std::fprintf(f, "  \"simulated_time_s\": %.6f,\n", w.time());
  std::fprintf(f, "  \"world_healthy\": %s,\n", w.healthy() ? "true" : "false");
  std::fprintf(f, "  \"object_dropped\": %s,\n", watch.dropped ? "true" : "false");
  std::fprintf(f, "  \"max_object_slip\": %.9g,\n", watch.max_slip);
  std::fprintf(f, "  \"max_friction_ratio\": %.9g,\n", watch.max_friction_ratio);
  std::fprintf(f, "  \"initial_object_position\": [%.9g, %.9g, %.9g],\n", watch.start.x(),
               watch.start.y(), watch.start.z());
  std::fprintf(f, "  \"final_object_position\": [%.9g, %.9g, %.9g],\n", p.x(), p.y(), p.z());
  std::fprintf(f, "  \"devices\": [\n");
  const char* names[4] = {"arm_left", "arm_right", "haptic_left", "haptic_right"};
  for (int i = 0; i < 4; ++i) {
    const can::DeviceCounters& c = *counters[static_cast<std::size_t>(i)];
    std::fprintf(f,
                 "    {\"device\": \"%s\", \"commands_accepted\": %llu, \"commands_rejected\": "
                 "%llu, \"commands_out_of_order\": %llu, \"commands_lost\": %llu, "
                 "\"states_sent\": %llu, \"tx_failures\": %llu}%s\n",
                 names[i], static_cast<unsigned long long>(c.commands_accepted),
                 static_cast<unsigned long long>(c.commands_rejected),
                 static_cast<unsigned long long>(c.commands_out_of_order),
                 static_cast<unsigned long long>(c.commands_lost),
                 static_cast<unsigned long long>(c.states_sent),
                 static_cast<unsigned long long>(c.tx_failures), i < 3 ? "," : "");
  }
  std::fprintf(f, "  ]\n}\n");
  std::fclose(f);
}

}  // namespace

int runOdePlant(const OdePlantOptions& o, const std::atomic<bool>& stop) {
  bf::Scenario scenario = bf::loadScenario(o.scenario);
  if (o.seed >= 0) scenario.sim.seed = static_cast<std::uint64_t>(o.seed);
  const auto& robot = scenario.system.robot;
  const auto left = bf::loadArmModel(robot, robot.X_W_base_left);
  const auto right = bf::loadArmModel(robot, robot.X_W_base_right);
  // The same world as --backend sim, but with drives that do not compensate gravity.
  sim::SimConfig config = scenario.sim;
  for (auto& arm : config.arms) arm.compensates_gravity = false;
  bf::SimBackend world = bf::makeSimBackend(scenario, config, left, right);
  const double dt = scenario.system.loop.period;

  // One socket for the four buses (see socketcan_hub.hpp: two system calls per cycle).
  can::SocketCanHub hub;
  if (auto st = hub.open(false); !st.ok()) {
    std::fprintf(stderr, "bimanual_can_emulator: %s (%s)\n", st.reason(),
                 std::strerror(hub.lastErrno()));
    return 1;
  }
  std::array<can::HubPort*, 4> ports{};
  for (std::size_t i = 0; i < 4; ++i) {
    const std::uint8_t node = kNodes[i % 2];
    const std::uint32_t id = i < 2 ? can::armCommandId(node) : can::hapticCommandId(node);
    hal::Status st;
    ports[i] = hub.addPort(o.interfaces[i].c_str(), &id, 1, &st);
    if (ports[i] == nullptr) {
      std::fprintf(stderr, "bimanual_can_emulator: %s on %s (%s)\n", st.reason(),
                   o.interfaces[i].c_str(), std::strerror(hub.lastErrno()));
      return 1;
    }
  }
  hub.setBatching(true);
  SimArmPlant arm_plants[2] = {{*world.world, *world.arms[0], 0},
                               {*world.world, *world.arms[1], 1}};
  SimHapticPlant haptic_plants[2] = {SimHapticPlant(*world.haptics[0]),
                                     SimHapticPlant(*world.haptics[1])};
  can::ArmDevice arms[2] = {{*ports[0], arm_plants[0], kNodes[0], dt},
                            {*ports[1], arm_plants[1], kNodes[1], dt}};
  can::HapticDevice haptics[2] = {{*ports[2], haptic_plants[0], kNodes[0], dt},
                                  {*ports[3], haptic_plants[1], kNodes[1], dt}};
  for (auto& a : arms) a.setDeferredReply(true);
  for (auto& h : haptics) h.setDeferredReply(true);
  auto pending = [&](int i) {
    return i < 2 ? arms[i].replyPending() : haptics[i - 2].replyPending();
  };
  auto serve = [&](int i) { return i < 2 ? arms[i].poll() : haptics[i - 2].poll(); };
  auto reply = [&](int i) { i < 2 ? arms[i].reply() : haptics[i - 2].reply(); };

  bf::ObjectWatch watch;
  watch.mu = scenario.object.mu;
  watch.begin(*world.world);

  if (o.rt_priority > 0) {
    sched_param sp{};
    sp.sched_priority = o.rt_priority;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0 || mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
      std::fprintf(stderr,
                   "bimanual_can_emulator: warning: SCHED_FIFO %d / mlockall not permitted\n",
                   o.rt_priority);
  }
  if (!o.ready_file.empty()) std::ofstream(o.ready_file) << "ready\n";

  pollfd pfd{hub.fd(), POLLIN, 0};
  // Boot handshake: each driver's start() sends an idle command and waits for the answer before
  // the next device starts, so until every device has been heard from, commands are answered at
  // once from the current (unstepped) world. Then lockstep: the world steps when every device
  // has its command of the cycle, or early when a device with a pending command already has the
  // next one (another device's command of this cycle was lost); those are counted.
  bool seen[4] = {false, false, false, false};
  bool lockstep = false;
  std::uint64_t steps = 0, early_steps = 0, wakeups = 0;
  const double t0 = nowS();
  double last_cmd = t0;
  bool any = false, served_since_check = false;
  while (!stop) {
    const int ready = ::poll(&pfd, 1, 20);
    // Clock reads are system calls too (~40 µs each in the HIL guest): only now and then.
    if (ready <= 0 || (++wakeups & 255u) == 0) {
      const double t = nowS();
      if (served_since_check) last_cmd = t;
      served_since_check = false;
      if (o.duration > 0.0 && t - t0 >= o.duration) break;
      if (o.idle_exit > 0.0 && any && t - last_cmd >= o.idle_exit) break;
      if (ready <= 0) continue;
    }
    (void)hub.receiveAll();
    bool ahead = false;
    for (int i = 0; i < 4; ++i)
      ahead = ahead || (pending(i) && ports[static_cast<std::size_t>(i)]->pending() > 0);
    if (!ahead) {
      for (int i = 0; i < 4; ++i) {
        if (!pending(i) && ports[static_cast<std::size_t>(i)]->pending() > 0 && serve(i) > 0) {
          seen[i] = true;
          any = served_since_check = true;
        }
      }
    }
    int n_pending = 0;
    for (int i = 0; i < 4; ++i) n_pending += pending(i) ? 1 : 0;
    if (!lockstep) {
      for (int i = 0; i < 4; ++i) reply(i);
      lockstep = seen[0] && seen[1] && seen[2] && seen[3];
    } else if (n_pending == 4 || (ahead && n_pending > 0)) {
      bf::stepPlant(world, watch, true);  // the plant starts grasped
      ++steps;
      if (n_pending < 4) ++early_steps;
      for (int i = 0; i < 4; ++i) reply(i);
    }
    (void)hub.flush();
  }
  const std::array<const can::DeviceCounters*, 4> counters = {
      &arms[0].counters(), &arms[1].counters(), &haptics[0].counters(), &haptics[1].counters()};
  if (!o.summary.empty())
    writeSummary(o.summary, scenario, *world.world, watch, steps, early_steps, counters);
  std::uint64_t accepted = 0, lost = 0, rejected = 0, sent = 0, tx_fail = 0;
  for (const auto* c : counters) {
    accepted += c->commands_accepted;
    lost += c->commands_lost;
    rejected += c->commands_rejected + c->commands_out_of_order;
    sent += c->states_sent;
    tx_fail += c->tx_failures;
  }
  const Vector3 p = world.world->boxComPosition();
  std::printf(
      "emulator plant=ode scenario=%s world_steps=%llu early_steps=%llu commands_accepted=%llu "
      "commands_lost=%llu commands_rejected=%llu states_sent=%llu tx_failures=%llu "
      "object_dropped=%d max_slip_mm=%.3f final_object=(%.4f,%.4f,%.4f)\n",
      scenario.name.c_str(), static_cast<unsigned long long>(steps),
      static_cast<unsigned long long>(early_steps), static_cast<unsigned long long>(accepted),
      static_cast<unsigned long long>(lost), static_cast<unsigned long long>(rejected),
      static_cast<unsigned long long>(sent), static_cast<unsigned long long>(tx_fail),
      watch.dropped ? 1 : 0, 1e3 * watch.max_slip, p.x(), p.y(), p.z());
  std::fflush(stdout);
  return 0;
}

}  // namespace bimanual::host
