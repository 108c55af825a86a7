// Headless stepping speed of the simulated world at dt = 1 ms: two arms (SimArm, FCI-like gravity
// compensation, joint PD written in the driver), pads, box, table. "idle": arms hold their start
// pose, box on the table, no arm contact. "grasp": both pads squeeze the lifted box (1.5x the
// minimum normal force). Counters: rt_factor = simulated seconds per wall second, contacts per
// step, and heap allocations per step (ODE's own memory, after warm-up).
// "grasp, QuickStep 40": the same grasp with the iterative stepper (SimConfig::stepper).
#include <benchmark/benchmark.h>

#include <cstdio>

#include "arm_grasp_util.hpp"
#include "bimanual/firmware/alloc_probe/alloc_probe.hpp"
#include "sim_test_util.hpp"

namespace bimanual::sim {
namespace {

// quick: the iterative stepper (test::quickStepConfig).
std::unique_ptr<SimWorld> makeWorld(bool quick) {
  const SimConfig c = quick ? test::quickStepConfig() : test::baseConfig();
  try {
    return SimWorld::create(c);
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return nullptr;
  }
}

void run(benchmark::State& state, bool grasp, bool quick = false) {
  auto w = makeWorld(quick);
  if (!w) {
    state.SkipWithError("world creation failed");
    return;
  }
  test::ArmGraspDriver drv;
  std::string error;
  const double Fn = 1.5 * w->boxMass() * 9.81 / (2.0 * w->config().box.mu);
  if (!drv.init(*w, Fn, error) || !drv.setLift(0.05, error)) {
    state.SkipWithError(error.c_str());
    return;
  }
  drv.enableLift();
  // Warm-up: idle holds the start pose (the reach never starts); grasp reaches, squeezes, lifts.
  const double t_reach = grasp ? 1.5 : 1e9;
  for (int k = 0; k < 3500; ++k) {
    drv.cycle(w->time(), t_reach, 2.0);
    w->step();
  }
  std::uint64_t steps = 0, contacts = 0;
  rt::armAllocationCounter();
  for (auto _ : state) {
    drv.cycle(w->time(), t_reach, 2.0);
    w->step();
    contacts += static_cast<std::uint64_t>(w->contactCount());
    ++steps;
  }
  const std::uint64_t allocs = rt::disarmAllocationCounter();
  if (!w->healthy()) state.SkipWithError(w->fault());
  state.SetItemsProcessed(static_cast<std::int64_t>(steps));
  state.counters["rt_factor"] =
      benchmark::Counter(static_cast<double>(steps) * w->config().dt, benchmark::Counter::kIsRate);
  state.counters["contacts_per_step"] = static_cast<double>(contacts) / static_cast<double>(steps);
  state.counters["allocs_per_step"] = static_cast<double>(allocs) / static_cast<double>(steps);
  state.counters["box_z"] = w->boxComPosition().z();
}

void BM_SimStep_Idle(benchmark::State& state) { run(state, false); }
void BM_SimStep_Grasp(benchmark::State& state) { run(state, true); }
void BM_SimStep_GraspQuickStep40(benchmark::State& state) { run(state, true, true); }
BENCHMARK(BM_SimStep_Idle)->Unit(benchmark::kMicrosecond)->MinTime(3.0);
BENCHMARK(BM_SimStep_Grasp)->Unit(benchmark::kMicrosecond)->MinTime(3.0);
BENCHMARK(BM_SimStep_GraspQuickStep40)->Unit(benchmark::kMicrosecond)->MinTime(3.0);

}  // namespace
}  // namespace bimanual::sim

BENCHMARK_MAIN();
