// The paper's torque-limit experiments (§IV) at the optimiser level, quasi-static on the model:
// an object target that runs far beyond what the arms can hold, fed to SEIKO and to IK without
// torque rows. SEIKO adapts the motion so that the static torques never exceed the limits; the IK
// variant drives a shoulder past its limit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "bimanual/control/math/lie.hpp"
#include "bimanual/host_tools/qp_file/qp_file.hpp"
#include "seiko_fixture.hpp"
#include "temp_dir.hpp"

namespace bimanual::seiko {
namespace {

using test::box;
using test::graspBox;
using test::kBoxWidth;
using test::kMidY;
using test::Scene;

constexpr double kDt = 1e-3;
// The torque rows hold exactly for the linearised torque; the nonlinear torque at the new state can
// exceed the limit by the O(|Δq|^2) linearisation error (seen: < 4e-4 N*m, 5e-6 of the limit).
constexpr double kTorqueTol = 1e-3;    // N*m
constexpr double kContactTol = 1e-6;   // N, N*m
constexpr double kResidualMax = 1e-6;  // N, N*m

struct Trace {
  int steps = 0, failures = 0;
  double max_torque_excess = -1e9;  // max_i |tau_i| - limit_i, N*m
  double max_shoulder_ratio = 0.0;  // max |tau_2| / (ratio * tau_max), both arms
  double min_contact_margin = 1e9;
  double max_residual = 0.0;
  int bind_step = -1;                // first step with a shoulder at its limit
  double progress_at_bind = 0.0;     // object progress (m or rad) at bind_step
  double max_lag_before_bind = 0.0;  // target progress - object progress before binding
  std::vector<double> progress;      // object progress per step
  Vector3 final_position_error = Vector3::Zero();  // adapted - commanded object position, m
};

// The limit SEIKO plans within: the configured one less its margin for the feedback terms.
double limitOf(const Scene& s, const SeikoConfig& c, int j) {
  const double tau_max = j < 7 ? s.left.tau_max(j) : s.right.tau_max(j - 7);
  return (1.0 - c.torque_margin) * c.torque_limit_ratio(j) * tau_max;
}

// Runs `steps` iterations; target_at(k) gives the object target, progress(o) the object's progress
// along the commanded motion and target_progress(k) the target's.
template <class TargetAt, class Progress, class TargetProgress>
Trace run(Seiko& seiko, const Scene& s, int steps, TargetAt target_at, Progress progress,
          TargetProgress target_progress) {
  Trace t;
  const SeikoConfig& c = seiko.config();
  t.progress.reserve(static_cast<std::size_t>(steps));
  for (int k = 0; k < steps; ++k) {
    EXPECT_TRUE(seiko.setObjectTarget(target_at(k)).ok());
    const SeikoOutput& o = seiko.step();
    ++t.steps;
    if (!o.success) ++t.failures;
    double shoulder = 0.0;
    for (int j = 0; j < 14; ++j) {
      const double tau = j < 7 ? o.tau_L(j) : o.tau_R(j - 7);
      t.max_torque_excess = std::max(t.max_torque_excess, std::abs(tau) - limitOf(s, c, j));
      if (j == 1 || j == 8) shoulder = std::max(shoulder, std::abs(tau) / limitOf(s, c, j));
    }
    t.max_shoulder_ratio = std::max(t.max_shoulder_ratio, shoulder);
    for (const Vector6* l : {&o.lambda_L, &o.lambda_R}) {
      t.min_contact_margin =
          std::min(t.min_contact_margin, contactWrenchConeMargin(c.object.contact, *l));
    }
    t.max_residual = std::max(t.max_residual, o.equilibrium_residual);
    const double p = progress(o);
    t.progress.push_back(p);
    t.final_position_error = o.X_W_O.p - target_at(k).p;
    if (t.bind_step < 0 && shoulder >= 1.0 - 1e-6) {
      t.bind_step = k;
      t.progress_at_bind = p;
    }
    if (t.bind_step < 0)
      t.max_lag_before_bind = std::max(t.max_lag_before_bind, target_progress(k) - p);
  }
  return t;
}

void printTrace(const char* name, const Trace& t) {
  std::printf(
      "%s: steps %d failures %d shoulder max %.4f of limit, torque excess %.2e N*m, contact margin "
      "%.3g, residual max %.2e, bind step %d at progress %.4f, lag before bind %.4f, final %.4f\n",
      name, t.steps, t.failures, t.max_shoulder_ratio, t.max_torque_excess, t.min_contact_margin,
      t.max_residual, t.bind_step, t.progress_at_bind, t.max_lag_before_bind, t.progress.back());
  std::printf("  final object position error (adapted - commanded): %.4f %.4f %.4f m\n",
              t.final_position_error.x(), t.final_position_error.y(), t.final_position_error.z());
}

// ---- Experiment 1: translation along +x ---------------------------------------------------------
// Deviation from the paper's numbers, measured on this model: with the shoulder ratio at 0.9
// (78.3 N*m) and a 5 kg box the shoulders peak at ~72 N*m when the arms reach their kinematic limit
// (x ~ 0.80 m), so the torque limit can never bind. Ratio 0.75 (65.25 N*m) binds at x ~ 0.74 m,
// well before the reach limit. Experiment 2 uses the paper's 0.9.
TEST(SeikoExperiments, TranslationStopsAtTheShoulderTorqueLimitAndPlainIkViolatesIt) {
  Scene s;
  SeikoConfig cfg;
  cfg.object = box(5.0);
  cfg.torque_limit_ratio(1) = cfg.torque_limit_ratio(8) = 0.75;
  Seiko seiko(s.left, s.right, cfg);
  ASSERT_TRUE(graspBox(s, seiko, Vector3(0.45, kMidY, 0.35), Vector3(0.0, 0.0, 0.5 * kBoxWidth)));
  const SE3 start = seiko.objectPose();

  // IK without torque rows or object model from the same state; its wrenches stay the converged
  // grasp wrenches, which still balance the box while the hands keep their orientation (checked).
  Seiko ik(s.left, s.right, [&] {
    SeikoConfig c = SeikoConfig::plainIk();
    c.object = cfg.object;
    c.torque_limit_ratio = cfg.torque_limit_ratio;
    return c;
  }());
  ASSERT_TRUE(ik.setState(seiko.q(), seiko.lambda(kLeft), seiko.lambda(kRight)).ok());
  ASSERT_TRUE(ik.setGrasp(seiko.grasp()).ok());
  ASSERT_TRUE(ik.setPostureTarget(seiko.postureTarget()).ok());
  ik.setMode(Mode::kBimanual);

  const double v = 0.1;  // m/s, for 10 s: the target ends 1 m ahead
  const int steps = 10000;
  auto target_at = [&](int k) {
    SE3 X = start;
    X.p.x() += v * kDt * (k + 1);
    return X;
  };
  auto progress = [&](const SeikoOutput& o) { return o.X_W_O.p.x() - start.p.x(); };
  auto target_progress = [&](int k) { return v * kDt * (k + 1); };

  // Every 50th QP of the run is recorded (200 problems) for the QP solver's oracle validation:
  // into a temporary file, or into $BIMANUAL_SEIKO_RECORD_QP (how tests/data/qp/seiko_recorded.qp
  // was made).
  const char* env = std::getenv("BIMANUAL_SEIKO_RECORD_QP");
  const bimanual::test::TempDir dir("seiko_qp");
  const std::string path = env != nullptr ? std::string(env) : dir.file("seiko.qp");
  qp::QpFileRecorder recorder;
  recorder.file = std::fopen(path.c_str(), "w");
  ASSERT_NE(recorder.file, nullptr) << path;
  recorder.stride = 50;
  qp::recordQps(seiko, &recorder);
  const Trace t = run(seiko, s, steps, target_at, progress, target_progress);
  qp::recordQps(seiko, nullptr);
  std::fclose(recorder.file);
  EXPECT_TRUE(recorder.ok);
  EXPECT_EQ(recorder.written, steps / 50);
  {
    std::ifstream in(path);
    qp::QpReader reader(in, path);
    qp::DynamicProblem p;
    int n = 0;
    while (reader.next(p)) {  // a malformed problem throws, naming the line
      ASSERT_EQ(p.vars(), kVars);
      ASSERT_EQ(p.eqs(), kEqRows);
      ASSERT_EQ(p.ineqs(), kIneqRows);
      ++n;
    }
    EXPECT_EQ(n, recorder.written);
  }
  printTrace("SEIKO translation", t);
  EXPECT_EQ(t.failures, 0);
  EXPECT_LE(t.max_torque_excess, kTorqueTol);
  EXPECT_GE(t.min_contact_margin, -kContactTol);
  EXPECT_LT(t.max_residual, kResidualMax);
  // Follows, then a shoulder limit binds...
  ASSERT_GE(t.bind_step, 0) << "the shoulder torque limit never bound";
  EXPECT_LT(t.max_lag_before_bind, 0.01);
  EXPECT_GT(t.progress_at_bind, 0.2);
  // ...and the object stops while the target runs on (0.7 m further after binding).
  const double after_bind = t.progress.back() - t.progress_at_bind;
  const double target_after_bind = target_progress(steps - 1) - target_progress(t.bind_step);
  std::printf("after binding: object %.4f m, target %.4f m; last second %.5f m\n", after_bind,
              target_after_bind, t.progress.back() - t.progress[steps - 1001]);
  EXPECT_GT(target_after_bind, 0.5);
  EXPECT_LT(after_bind, 0.03);
  EXPECT_LT(t.progress.back() - t.progress[steps - 1001], 0.003);  // < 3 mm/s vs 100 mm/s

  const Trace u = run(ik, s, steps, target_at, progress, target_progress);
  printTrace("plain IK translation", u);
  EXPECT_GT(u.max_shoulder_ratio, 1.05) << "plain IK should drive a shoulder past its limit";
  EXPECT_GT(u.max_torque_excess, 3.0);
  // The hands' orientation drifts a little as the arms stretch, so the held wrenches leave a small
  // unbalanced force (< 1 % of the 49 N weight): the torques above are those of a valid grasp.
  EXPECT_LT(u.max_residual, 0.5) << "the held grasp wrenches must still balance the box";
  EXPECT_GT(u.progress.back(), t.progress.back() + 0.03);
}

// ---- Experiment 2: rotation about world x with the CoM off the hands' centre --------------------
// The paper's rotation stops where a shoulder binds; here it lags but does not stop, and that is
// what the optimum is on this model: a rotation about x through the CoM leaves the total load on
// the two shoulders unchanged (the CoM's x, the lever arm of joint 2, does not move), it only
// shifts load towards the lower hand. Once that arm's shoulder binds, SEIKO moves load back to the
// other arm through the contact wrenches (normal forces and centres of pressure, inside the
// friction and CoP rows) and rotates on, more slowly. Measured: the right shoulder (its hand on the
// box's -y face goes down) binds at 0.92 rad while the left one falls to ~0 of its limit, then
// carries load again; normal-force bounds of 100 N and CoP half-sizes of 0.02 m did not change
// this (or made the grasp infeasible).
TEST(SeikoExperiments, RotationKeepsTheShoulderAtItsLimitAndIkWithoutTorqueRowsViolatesIt) {
  Scene s;
  SeikoConfig cfg;  // paper: shoulders at 0.9
  cfg.object = box(5.0);
  // CoM 0.1 m ahead of and 0.05 m above the pads' centre line (L: x = world x, y = world z).
  const Vector3 p_L_com(0.1, 0.05, 0.5 * kBoxWidth);
  Seiko seiko(s.left, s.right, cfg);
  ASSERT_TRUE(graspBox(s, seiko, Vector3(0.45, kMidY, 0.35), p_L_com));
  const SE3 start = seiko.objectPose();

  // Without torque rows but with the object model, so its wrenches are a valid distribution.
  Seiko ik(s.left, s.right, [&] {
    SeikoConfig c = SeikoConfig::withoutTorqueLimits();
    c.object = cfg.object;
    return c;
  }());
  ASSERT_TRUE(ik.setState(seiko.q(), seiko.lambda(kLeft), seiko.lambda(kRight)).ok());
  ASSERT_TRUE(ik.setGrasp(seiko.grasp()).ok());
  ASSERT_TRUE(ik.setPostureTarget(seiko.postureTarget()).ok());
  ik.setMode(Mode::kBimanual);

  const double w = 0.25;  // rad/s for 10 s: 2.5 rad
  const int steps = 10000;
  auto target_at = [&](int k) {
    SE3 X = start;
    X.R = Eigen::AngleAxisd(w * kDt * (k + 1), Vector3::UnitX()).toRotationMatrix() * start.R;
    return X;
  };
  auto progress = [&](const SeikoOutput& o) {
    return lie::so3Log(o.X_W_O.R * start.R.transpose()).dot(Vector3::UnitX());
  };
  auto target_progress = [&](int k) { return w * kDt * (k + 1); };

  const Trace t = run(seiko, s, steps, target_at, progress, target_progress);
  printTrace("SEIKO rotation", t);
  EXPECT_EQ(t.failures, 0);
  EXPECT_LE(t.max_torque_excess, kTorqueTol);
  EXPECT_GE(t.min_contact_margin, -kContactTol);
  EXPECT_LT(t.max_residual, kResidualMax);
  ASSERT_GE(t.bind_step, 0) << "the shoulder torque limit never bound";
  EXPECT_GT(t.progress_at_bind, 0.5);
  // After binding, the rotation falls further behind the target: it is adapted, not followed.
  const double final_lag = target_progress(steps - 1) - t.progress.back();
  std::printf("rotation lag: before binding <= %.3f rad, at the end %.3f rad\n",
              t.max_lag_before_bind, final_lag);
  EXPECT_GT(final_lag, t.max_lag_before_bind + 0.1);

  const Trace u = run(ik, s, steps, target_at, progress, target_progress);
  printTrace("IK without torque rows, rotation", u);
  EXPECT_GT(u.max_shoulder_ratio, 1.1);
  EXPECT_GE(u.min_contact_margin, -kContactTol);
}

}  // namespace
}  // namespace bimanual::seiko
