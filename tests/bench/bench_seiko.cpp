// bench_seiko: one Task-Space SEIKO cycle (linearise + build + QP solve, once or as the SQP budget
// allows) along a synthetic teleoperation trajectory (5 kg box, translation along x and rotation
// about x, both sinusoidal), warm and cold started, one iteration a cycle and budgeted (up to 4
// within 0.4 ms); and the cycles / time to converge to a fixed target.
// Per-cycle times come from SEIKO's own CLOCK_MONOTONIC stamps and are reported as counters:
// p50_us, p99_us, max_us (whole cycle), build_share (linearise + build) and solve_share; the SQP
// iterations per cycle as sqp_p50, sqp_p99, sqp_mean.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "seiko_fixture.hpp"

namespace bimanual::seiko {
namespace {

struct Setup {
  test::Scene scene;
  SeikoConfig cfg;
  Vector14 q0;
  Vector6 lL0, lR0;
  GraspGeometry grasp;
  SE3 start;
  Setup() {
    cfg.object = test::box(5.0);
    Seiko s(scene.left, scene.right, cfg);
    test::graspBox(scene, s, Vector3(0.45, test::kMidY, 0.35),
                   Vector3(0.03, 0.02, 0.5 * test::kBoxWidth));
    q0 = s.q();
    lL0 = s.lambda(kLeft);
    lR0 = s.lambda(kRight);
    grasp = s.grasp();
    start = s.objectPose();
  }
  void prepare(Seiko& s) const {
    test::require(s.setState(q0, lL0, lR0));
    test::require(s.setGrasp(grasp));
    test::require(s.setPostureTarget(q0));
    s.setMode(Mode::kBimanual);
    test::require(s.setObjectTarget(start));
  }
  SE3 target(int k) const {
    const double t = 1e-3 * k;
    SE3 X = start;
    X.p.x() += 0.15 * std::sin(2.0 * M_PI * 0.2 * t);
    X.p.z() += 0.05 * std::sin(2.0 * M_PI * 0.3 * t);
    X.R = Eigen::AngleAxisd(0.4 * std::sin(2.0 * M_PI * 0.15 * t), Vector3::UnitX())
              .toRotationMatrix() *
          start.R;
    return X;
  }
};

const Setup& setup() {
  static const Setup s;
  return s;
}

double percentile(std::vector<double>& v, double p) {
  const auto k = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

// Up to 4 SQP iterations within 0.4 ms, until |Δq|_inf < 1e-6 rad and |Δλ|_inf < 1e-2 N.
SqpBudget budgeted() {
  SqpBudget b;
  b.max_iterations = 4;
  b.time_budget = 4e-4;
  b.joint_tolerance = 1e-6;
  b.wrench_tolerance = 1e-2;
  return b;
}

void iteration(benchmark::State& state, bool warm, const SqpBudget& sqp = SqpBudget{}) {
  const Setup& su = setup();
  SeikoConfig cfg = su.cfg;
  cfg.warm_start = warm;
  cfg.sqp = sqp;
  Seiko seiko(su.scene.left, su.scene.right, cfg);
  su.prepare(seiko);
  constexpr int kTrajectory = 20000;  // 20 s, then the trajectory restarts from the grasp
  std::vector<double> total, sqp_iterations;
  total.reserve(1 << 20);
  sqp_iterations.reserve(1 << 20);
  double build = 0.0, solve = 0.0, qp_iterations = 0.0;
  int k = 0, failures = 0;
  for (auto _ : state) {
    const Status set = seiko.setObjectTarget(su.target(k));
    const SeikoOutput& o = seiko.step();
    benchmark::DoNotOptimize(&o);
    if (!o.success || !set.ok()) ++failures;
    const double b = static_cast<double>(o.build_ns + o.linearise_ns);
    const double s = static_cast<double>(o.solve_ns);
    build += b;
    solve += s;
    qp_iterations += o.qp_iterations;
    if (total.size() < total.capacity()) {
      total.push_back(1e-3 * (b + s));
      sqp_iterations.push_back(o.sqp_iterations);
    }
    if (++k == kTrajectory) {
      state.PauseTiming();
      su.prepare(seiko);
      k = 0;
      state.ResumeTiming();
    }
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["p50_us"] = percentile(total, 0.50);
  state.counters["p99_us"] = percentile(total, 0.99);
  state.counters["max_us"] = *std::max_element(total.begin(), total.end());
  state.counters["build_share"] = build / (build + solve);
  state.counters["solve_share"] = solve / (build + solve);
  state.counters["build_us"] = 1e-3 * build / n;
  state.counters["solve_us"] = 1e-3 * solve / n;
  state.counters["qp_iters"] = qp_iterations / n;
  state.counters["failures"] = failures;
  double sum = 0.0;
  for (double v : sqp_iterations) sum += v;
  state.counters["sqp_mean"] = sum / static_cast<double>(sqp_iterations.size());
  state.counters["sqp_p50"] = percentile(sqp_iterations, 0.50);
  state.counters["sqp_p99"] = percentile(sqp_iterations, 0.99);
}

void BM_SeikoIterationWarm(benchmark::State& state) { iteration(state, true); }
void BM_SeikoIterationCold(benchmark::State& state) { iteration(state, false); }
BENCHMARK(BM_SeikoIterationWarm)->Iterations(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SeikoIterationCold)->Iterations(100000)->Unit(benchmark::kMicrosecond);
void BM_SeikoCycleBudgeted(benchmark::State& state) { iteration(state, true, budgeted()); }
BENCHMARK(BM_SeikoCycleBudgeted)->Iterations(100000)->Unit(benchmark::kMicrosecond);

// Converging to a fixed target: the object target is offset from the grasp (2 cm along x, 1 cm
// along z, 0.05 rad about x) and SEIKO iterates until |Δq|_inf < 1e-7 rad (cap 20000 iterations;
// the wrenches keep drifting slowly under the small torque-minimisation weight, so |Δλ| is not part
// of the criterion).
// Counters: sqp_iters (QPs) and cycles per converged solve; the benchmark time is per converged
// solve. The cycles are the plan's own time in ms: the velocity rows bound each cycle's motion.
void converge(benchmark::State& state, const SqpBudget& sqp) {
  const Setup& su = setup();
  SeikoConfig cfg = su.cfg;
  cfg.sqp = sqp;
  Seiko seiko(su.scene.left, su.scene.right, cfg);
  SE3 target = su.start;
  target.p += Vector3(0.02, 0.0, 0.01);
  target.R = Eigen::AngleAxisd(0.05, Vector3::UnitX()).toRotationMatrix() * su.start.R;
  double iterations = 0.0, cycles = 0.0;
  int unconverged = 0;
  for (auto _ : state) {
    state.PauseTiming();
    su.prepare(seiko);
    test::require(seiko.setObjectTarget(target));
    state.ResumeTiming();
    int it = 0;
    for (; it < 20000; ++it) {
      const SeikoOutput& o = seiko.step();
      iterations += o.sqp_iterations;
      if (o.step_norm_q < 1e-7) break;  // the cycle moved the joints no more
    }
    if (it == 20000) ++unconverged;
    cycles += it + 1;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["sqp_iters"] = iterations / n;
  state.counters["cycles"] = cycles / n;
  state.counters["unconverged"] = unconverged;
}
void BM_SeikoConverge(benchmark::State& state) { converge(state, SqpBudget{}); }
void BM_SeikoConvergeBudgeted(benchmark::State& state) { converge(state, budgeted()); }
BENCHMARK(BM_SeikoConverge)->Iterations(5)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SeikoConvergeBudgeted)->Iterations(5)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace bimanual::seiko

BENCHMARK_MAIN();
