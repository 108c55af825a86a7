// The interaction controller in closed loop on the simulated arms (issue: FIC, admittance and
// operator modes): the whole pipeline of bimanual_fw (SEIKO, interaction controller, operator
// mapping, the loop's safety) drives the ODE arms.
//  - A person pushes one hand with 20 N for 2 s: the hand yields like the configured impedance,
//    stays put while pushed, and returns to within 2 mm of where it was.
//  - The remote operator moves the held box with 0, 10 and 50 ms of transport delay between the
//    haptic devices and the controller (both directions): the loop stays stable, the tracking
//    error stays bounded and does not grow, the devices come to rest.
//  - The remote operator's devices over a link (bimanual_fw --haptic dds, firmware/remote): a
//    handle held up lifts the box through the same operator mapping; a link gone quiet holds the
//    command; the loop allocates nothing with them.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <thread>

#include "bimanual/firmware/alloc_probe/alloc_probe.hpp"
#include "bimanual/firmware/remote/remote_haptic.hpp"
#include "bimanual/firmware/run/run.hpp"
#include "bimanual/hal/clock.hpp"
#include "temp_dir.hpp"
#include "test_paths.hpp"

namespace bimanual::firmware {
namespace {

// The controller as bimanual_fw configures it, with the feedback designed for `round_trip_delay`.
pipeline::ControllerConfig controllerFor(const Scenario& s, double round_trip_delay) {
  pipeline::ControllerConfig c = controllerConfigFor(s, true);
  c.op.feedback.round_trip_delay = round_trip_delay;
  return c;
}

// The scenario without its station commands: the test requests the modes itself.
Scenario withoutStation(Scenario s) {
  s.commands.clear();
  return s;
}

// One closed-loop run: bimanual_fw's Run (backend, controller, loop and the schedule of a cycle).
class Rig {
 public:
  explicit Rig(const Scenario& scenario, double round_trip_delay = 0.0,
               const RunOptions& options = {})
      : run_(withoutStation(scenario), options, controllerFor(scenario, round_trip_delay)) {}

  // Runs until `t_end` (s); `each(t)` is called before every cycle.
  template <class Each>
  void runUntil(double t_end, Each each) {
    rt::AllocationScope scope;  // counts the loop's cycles (and `each`), not the physics
    while (run_.time() < t_end - 1e-9) {
      each(run_.time());
      run_.cycle(false);
    }
    allocations_ += scope.count();
  }
  void runUntil(double t_end) {
    runUntil(t_end, [](double) {});
  }

  SimBackend& backend() { return *run_.sim(); }
  ControlLoop& loop() { return run_.loop(); }
  std::uint64_t allocations() const { return allocations_; }

 private:
  Run run_;
  std::uint64_t allocations_ = 0;
};

Scenario boxScenario() {
  return loadScenario(test::sourcePath("config/scenarios/box_translation.yaml"));
}

void expectNoFault(const ControlLoop& loop) {
  EXPECT_NE(loop.stateMachine().mode(), Mode::kFault);
  const StateMachine& sm = loop.stateMachine();
  for (std::uint64_t i = sm.firstEvent(); i < sm.eventCount(); ++i) {
    EXPECT_EQ(sm.event(i).fault, FaultCode::kNone) << toString(sm.event(i).fault);
  }
}

// ---- A push on a free hand ------------------------------------------------------------------
// Independent teleoperation with the devices at rest: SEIKO keeps both hand targets, the
// Cartesian NLPD and the joint PD hold them. The NLPD's saturation force f_lin bounds the force a
// hand opposes to a push (Table I: 10-40 N; the configured default is 20 N).
struct PushRun {
  double deflection_max = 0.0;    // m, from the pose before the push
  double drift_last_half = 0.0;   // m, over the last 0.5 s of the push
  double return_error = 0.0;      // m, 5 s after the push ended
  double other_hand_moved = 0.0;  // m
};

PushRun pushLeftHand(double f_lin, const Vector3& push_W) {
  Scenario s = boxScenario();
  s.start_grasped = false;  // arms in their ready pose, the box on the table out of reach
  s.sim.remote_script.clear();
  s.system.fic.cartesian.linear.f = f_lin;
  Rig rig(s);
  rig.loop().request(Request::kTeleop);
  rig.runUntil(1.0);
  EXPECT_EQ(rig.loop().stateMachine().mode(), Mode::kTeleop);
  sim::SimWorld& world = *rig.backend().world;
  const Vector3 p_before = world.padContactPose(pipeline::kLeft).p;
  const Vector3 p_other_before = world.padContactPose(pipeline::kRight).p;
  PushRun r;
  Vector3 p_late = Vector3::Zero();
  rig.runUntil(4.0, [&](double t) {  // 3 s of push
    world.addHandForce(pipeline::kLeft, push_W);
    const Vector3 p = world.padContactPose(pipeline::kLeft).p;
    r.deflection_max = std::max(r.deflection_max, (p - p_before).norm());
    if (std::abs(t - 3.5) < 5e-4) p_late = p;
    if (t > 3.5) r.drift_last_half = std::max(r.drift_last_half, (p - p_late).norm());
  });
  rig.runUntil(9.0);
  r.return_error = (world.padContactPose(pipeline::kLeft).p - p_before).norm();
  r.other_hand_moved = (world.padContactPose(pipeline::kRight).p - p_other_before).norm();
  std::printf(
      "f_lin %.0f N, push (%.0f %.0f %.0f) N on the left hand for 3 s: deflection max %.2f mm, "
      "drift over the push's last 0.5 s %.3f mm; 5 s after release %.3f mm from the start; other "
      "hand moved %.3f mm\n",
      f_lin, push_W.x(), push_W.y(), push_W.z(), 1e3 * r.deflection_max, 1e3 * r.drift_last_half,
      1e3 * r.return_error, 1e3 * r.other_hand_moved);
  expectNoFault(rig.loop());
  return r;
}

// With f_lin = 40 N (Table I's upper value) the hand holds: it yields by about push / k_p
// (k_p = f/d = 500 N/m: 40 mm) and stays there, then returns.
TEST(ClosedLoop, AHandHoldsUnderA20NPushAndReturnsWithin2mm) {
  for (const Vector3& push :
       {Vector3(0.0, 20.0, 0.0), Vector3(20.0, 0.0, 0.0), Vector3(0.0, 0.0, -20.0)}) {
    const PushRun r = pushLeftHand(40.0, push);
    EXPECT_GT(r.deflection_max, 0.01);
    EXPECT_LT(r.deflection_max, 0.06);
    EXPECT_LT(r.drift_last_half, 0.0005);  // held, not creeping away
    EXPECT_LT(r.return_error, 0.002);
    EXPECT_LT(r.other_hand_moved, 0.001);  // independent mode: the other hand is not dragged
  }
}

// With the default f_lin = 20 N a 20 N push meets the impedance's force bound: the hand gives way
// past the saturation distance d (80 mm) instead of pushing back harder, as FIC intends; it
// still returns once the push ends.
TEST(ClosedLoop, APushAtTheSaturationForceMovesTheHandBeyondDAndItReturns) {
  const PushRun r = pushLeftHand(20.0, Vector3(0.0, 20.0, 0.0));
  EXPECT_GT(r.deflection_max, 0.08);
  EXPECT_LT(r.return_error, 0.005);
}

// ---- Operator transport delay ---------------------------------------------------------------
// The right device moves the held box (bimanual, twist mode): up, sideways, back; the box is then
// held for 4 s. The same motion with the device state and the force feedback delayed.
struct DelayRun {
  double error_moving_max = 0.0;   // |object truth - commanded target| while the operator moves, m
  double error_hold_first = 0.0;   // max over the first second of the hold
  double error_hold_last = 0.0;    // max over the last second
  double device_speed_last = 0.0;  // max device handle speed over the last second, m/s
  double slip_max = 0.0;           // object in the left hand frame, m
  bool dropped = false;
};

std::string writeOperatorScript(const test::TempDir& dir) {
  const std::string path = dir.file("closed_loop_delay.op");
  std::ofstream out(path);
  out << "# time command device x y z roll pitch yaw\n"
         "0.0 pose right 0 0 0 0 0 0\n"
         "1.0 pose right 0 0 0 0 0 0\n"
         "1.2 pose right 0 0 0.02 0 0 0\n"
         "2.2 pose right 0 0 0.02 0 0 0\n"
         "2.4 pose right 0 0.02 0 0 0 0\n"
         "3.4 pose right 0 0.02 0 0 0 0\n"
         "3.6 pose right 0 -0.02 0 0 0 0\n"
         "4.6 pose right 0 -0.02 0 0 0 0\n"
         "4.8 pose right 0 0 0 0 0 0\n"
         "9.0 pose right 0 0 0 0 0 0\n"
         "0.0 pose left 0 0 0 0 0 0\n"
         "9.0 pose left 0 0 0 0 0 0\n";
  return path;
}

// `delay` each way; the feedback is designed for `designed_round_trip`.
DelayRun runWithDelay(double delay, double designed_round_trip) {
  const test::TempDir dir("closed_loop");
  Scenario s = boxScenario();
  s.sim.remote_script = writeOperatorScript(dir);
  s.sim.haptic.command_delay = delay;
  s.sim.haptic.feedback_delay = delay;
  Rig rig(s, designed_round_trip);
  sim::SimWorld& world = *rig.backend().world;
  const auto& out = rig.loop().outputs();
  rig.loop().request(Request::kTeleop);
  rig.runUntil(0.01);
  rig.loop().request(Request::kBimanual);
  DelayRun r;
  const Vector3 p_L_start =
      world.padContactPose(pipeline::kLeft).inverse() * world.boxComPosition();
  rig.runUntil(9.0, [&](double t) {
    const double e = (world.boxComPosition() - out.X_W_O_commanded.p).norm();
    if (t > 1.0 && t < 5.0) r.error_moving_max = std::max(r.error_moving_max, e);
    if (t >= 5.0 && t < 6.0) r.error_hold_first = std::max(r.error_hold_first, e);
    if (t >= 8.0) {
      r.error_hold_last = std::max(r.error_hold_last, e);
      for (int d = 0; d < 2; ++d) {
        r.device_speed_last = std::max(r.device_speed_last, world.device(d).state().v.norm());
      }
    }
    const Vector3 p_L = world.padContactPose(pipeline::kLeft).inverse() * world.boxComPosition();
    r.slip_max = std::max(r.slip_max, (p_L - p_L_start).norm());
    if (world.boxComPosition().z() < s.object.position.z() - 0.1) r.dropped = true;
  });
  EXPECT_EQ(rig.loop().stateMachine().mode(), Mode::kBimanual);
  expectNoFault(rig.loop());
  EXPECT_EQ(rig.backend().haptics[1]->commandDelaySteps(), std::lround(delay * 1e3));
  EXPECT_EQ(rig.allocations(), 0u) << "over 9000 cycles of the whole loop with the delay lines";
  return r;
}

void printRun(const char* what, double delay, const DelayRun& r) {
  std::printf(
      "%s, delay %2.0f ms each way: tracking error moving max %.2f mm, hold first s %.2f mm, last "
      "s %.2f mm; device speed last s %.1f mm/s; slip %.2f mm\n",
      what, 1e3 * delay, 1e3 * r.error_moving_max, 1e3 * r.error_hold_first,
      1e3 * r.error_hold_last, 1e3 * r.device_speed_last, 1e3 * r.slip_max);
}

// The feedback designed for the link's round trip (FeedbackConfig::round_trip_delay).
TEST(ClosedLoop, OperatorDelayOf10And50msKeepsTheLoopStable) {
  for (const double delay : {0.0, 0.010, 0.050}) {
    SCOPED_TRACE("delay " + std::to_string(delay) + " s");
    const DelayRun r = runWithDelay(delay, 2.0 * delay);
    printRun("feedback designed for the delay", delay, r);
    EXPECT_FALSE(r.dropped);
    EXPECT_LT(r.slip_max, 0.005);
    EXPECT_LT(r.error_moving_max, 0.05);                      // bounded
    EXPECT_LE(r.error_hold_last, r.error_hold_first + 1e-4);  // no growth
    EXPECT_LT(r.error_hold_last, 0.01);
    EXPECT_LT(r.device_speed_last, 0.005);  // the handles come to rest: no sustained oscillation
  }
}

// The contrast: the feedback designed for devices on this computer, behind a 100 ms round trip,
// keeps the operator's handle oscillating (a limit cycle of the hand spring against the delayed
// centring spring and damper), which the test above would catch.
TEST(ClosedLoop, FeedbackNotDesignedForA100msRoundTripOscillates) {
  const DelayRun r = runWithDelay(0.050, 0.0);
  printRun("feedback designed for no delay", 0.050, r);
  EXPECT_GT(r.device_speed_last, 0.05);
}

// ---- Devices at rest ------------------------------------------------------------------------
// The simulated Sigma.7s held still by the operator's hands (no script): their handles rest a
// little off centre, which twist mode would integrate into a drift without its dead band.
TEST(ClosedLoop, DevicesAtRestCommandNoMotionFor60s) {
  Scenario s = boxScenario();
  s.sim.remote_script.clear();
  Rig rig(s);
  const auto& out = rig.loop().outputs();
  rig.loop().request(Request::kTeleop);
  rig.runUntil(0.01);
  rig.loop().request(Request::kBimanual);
  rig.runUntil(0.5);
  const SE3 start = out.X_W_O_commanded;
  double offset = 0.0;
  rig.runUntil(60.5, [&](double) {
    offset = std::max(offset, rig.backend().world->device(1).state().x.norm());
  });
  const double moved = (out.X_W_O_commanded.p - start.p).norm();
  std::printf(
      "devices at rest for 60 s: the right handle up to %.3f mm off centre, the object "
      "command moved %.4f mm\n",
      1e3 * offset, 1e3 * moved);
  EXPECT_LT(moved, 1e-4);
  EXPECT_GT(offset, 0.0) << "the handle does rest off its centre (what the dead band is for)";
  expectNoFault(rig.loop());
}

// ---- A scenario's station targets -------------------------------------------------------------
// The scenario's timed commands (its scripted operator station), as bimanual_fw runs them.
TimedCommand stationTarget(double t, CommandKind kind, const Vector3& p,
                           const Eigen::Quaterniond& q, std::uint8_t hand = 0) {
  TimedCommand c;
  c.t = t;
  c.command.kind = static_cast<std::uint8_t>(kind);
  c.command.hand = hand;
  c.command.position_W = {p.x(), p.y(), p.z()};
  c.command.orientation_W = {q.w(), q.x(), q.y(), q.z()};
  return c;
}

TEST(ClosedLoop, AScenariosObjectTargetMovesTheObjectAndAHandTargetTheHand) {
  Scenario s = boxScenario();  // station: teleop at 10 ms, bimanual at 20 ms
  s.sim.remote_script.clear();
  const Vector3 target(0.47, -0.30, 0.40);
  const Eigen::Quaterniond q_O(
      Eigen::AngleAxisd(0.5 * M_PI, Vector3::UnitX()));  // O: the left pad's axes
  s.commands.push_back(stationTarget(0.5, CommandKind::kObjectTarget, target, q_O));
  firmware::Run run(s, RunOptions{});
  while (run.time() < 4.0) run.cycle(false);
  const auto& out = run.loop().outputs();
  const Vector3 box = run.sim()->world->boxComPosition();
  std::printf(
      "scenario object target (0.47, -0.30, 0.40): command %.2f mm from it, box at "
      "(%.4f, %.4f, %.4f)\n",
      1e3 * (out.X_W_O_commanded.p - target).norm(), box.x(), box.y(), box.z());
  // Within 1 mm, not exactly: the feedback spring pulls the simulated operator's compliant hand
  // (and so the handle) out of its dead band while SEIKO's adaptation catches up.
  EXPECT_LT((out.X_W_O_commanded.p - target).norm(), 0.001);
  EXPECT_LT((box - target).norm(), 0.005);

  // Teleop: the right hand 2 cm away from the box (-y), from the station's hand target.
  Scenario h = boxScenario();
  h.sim.remote_script.clear();
  h.commands.resize(1);  // teleop only
  const SE3 X_W_R = rightGraspPose(h.graspCentre(), h.graspWidth());
  const Vector3 away = X_W_R.p - Vector3(0.0, 0.02, 0.0);
  h.commands.push_back(stationTarget(0.5, CommandKind::kHandTarget, away,
                                     Eigen::Quaterniond(X_W_R.R), pipeline::kRight));
  firmware::Run teleop(h, RunOptions{});
  while (teleop.time() < 3.0) teleop.cycle(false);
  EXPECT_EQ(teleop.loop().stateMachine().mode(), Mode::kTeleop);
  const Vector3 pad = teleop.sim()->world->padContactPose(pipeline::kRight).p;
  std::printf("scenario hand target: the right pad %.2f mm from it\n", 1e3 * (pad - away).norm());
  EXPECT_LT((pad - away).norm(), 0.002);
  // What the page draws in teleop: the hand's command and SEIKO's adapted hand pose, both there.
  const auto& hands = teleop.loop().outputs();
  EXPECT_LT((hands.X_W_H_commanded[pipeline::kRight].p - away).norm(), 0.001);
  EXPECT_LT((hands.X_W_H_adapted[pipeline::kRight].p - away).norm(), 0.001);
  EXPECT_LT(
      (hands.X_W_H_commanded[pipeline::kLeft].p - leftGraspPose(h.graspCentre(), h.graspWidth()).p)
          .norm(),
      0.002);
}

// ---- Remote devices ---------------------------------------------------------------------------
// Both devices are RemoteHaptic (as bimanual_fw --haptic dds makes them); the test is their link,
// posting a state every 16 cycles (60 Hz) as the console does.
struct RemoteRig {
  std::array<std::unique_ptr<RemoteHaptic>, 2> devices;
  std::unique_ptr<Rig> rig;
  std::uint64_t seq = 0;

  RemoteRig() {
    RunOptions options;
    for (int h = 0; h < 2; ++h) {
      auto& d = devices[static_cast<std::size_t>(h)];
      d = std::make_unique<RemoteHaptic>(h, RemoteHapticConfig{});
      EXPECT_TRUE(d->open().ok() && d->configure().ok() && d->start().ok());
      options.haptics[static_cast<std::size_t>(h)] = d.get();
    }
    rig = std::make_unique<Rig>(boxScenario(), 0.0, options);
  }
  void post(const Eigen::Vector3d& right_D) {
    for (int h = 0; h < 2; ++h) {
      hal::HapticState s;
      s.position = h == 1 ? right_D : Eigen::Vector3d::Zero();
      s.sequence = ++seq;
      (void)devices[static_cast<std::size_t>(h)]->post(s, hal::monotonicNs());
    }
  }
};

TEST(ClosedLoop, ARemoteHandleLiftsTheBoxAndALinkGoneQuietHoldsIt) {
  RemoteRig r;
  Rig& rig = *r.rig;
  const auto& out = rig.loop().outputs();
  rig.loop().request(Request::kTeleop);
  rig.runUntil(0.01, [&](double) { r.post(Eigen::Vector3d::Zero()); });
  rig.loop().request(Request::kBimanual);
  long k = 0;
  rig.runUntil(0.5, [&](double) {
    if (k++ % 16 == 0) r.post(Eigen::Vector3d::Zero());
  });
  const double z0 = rig.backend().world->boxComPosition().z();
  rig.runUntil(1.5, [&](double) {  // the handle 2 cm up, twist mode: 4 cm/s
    if (k++ % 16 == 0) r.post(Eigen::Vector3d(0.0, 0.0, 0.02));
  });
  EXPECT_EQ(r.devices[1]->link(), RemoteLink::kLive);
  const double lift = rig.backend().world->boxComPosition().z() - z0;
  std::printf("remote handle 2 cm up for 1 s: the box rose %.1f mm\n", 1e3 * lift);
  EXPECT_GT(lift, 0.02);
  // The link goes quiet with the handle still up: after the link age, the command holds.
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  rig.runUntil(1.51);
  EXPECT_EQ(r.devices[1]->link(), RemoteLink::kLost);
  const Vector3 held = out.X_W_O_commanded.p;
  rig.runUntil(2.5);
  EXPECT_LT((out.X_W_O_commanded.p - held).norm(), 1e-9) << "no motion on stale input";
  EXPECT_EQ(rig.loop().stateMachine().mode(), Mode::kBimanual) << "holding, not faulted";
  expectNoFault(rig.loop());
  EXPECT_EQ(rig.allocations(), 0u) << "the loop with remote devices, their link posting";
}

}  // namespace
}  // namespace bimanual::firmware
