// SEIKO never allocates after construction: 10^4 cycles with a moving target, run-time
// configuration changes (from k = 3000 up to 4 SQP iterations a cycle; from k = 6000 a time
// budget of 1 ns, which stops every cycle after its first QP, whatever the machine's speed; from
// k = 8000 to 8999 an object too heavy for the pads, planned by the soft fallback) and grasp checks
// (with their text) count zero heap allocations.
#include <gtest/gtest.h>

#include "bimanual/firmware/alloc_probe/alloc_probe.hpp"
#include "seiko_fixture.hpp"

namespace bimanual::seiko {
namespace {

TEST(SeikoAlloc, TenThousandIterationsAllocateNothing) {
  ASSERT_TRUE(rt::allocationProbeActive());
  test::Scene s;
  SeikoConfig cfg;
  cfg.object = test::box(3.0);
  Seiko seiko(s.left, s.right, cfg);
  ASSERT_TRUE(test::graspBox(s, seiko, Vector3(0.45, test::kMidY, 0.35),
                             Vector3(0, 0, 0.5 * test::kBoxWidth)));
  const SE3 start = seiko.objectPose();
  ObjectModel heavier = cfg.object;
  heavier.mass = 4.0;
  ObjectModel too_heavy = cfg.object;
  too_heavy.mass = 14.0;  // beyond 2 mu f_max: infeasible, the soft fallback plans
  SeikoConfig budgeted = cfg;
  budgeted.sqp.max_iterations = 4;
  budgeted.sqp.joint_tolerance = 1e-9;
  SeikoConfig timed = budgeted;
  timed.sqp.time_budget = 1e-9;
  int ok = 0, refused = 0, holdable = 0, several = 0, budget_stops = 0, soft = 0;
  std::uint64_t allocations = 0;
  {
    rt::AllocationScope scope;
    for (int k = 0; k < 10000; ++k) {
      SE3 target = start;
      target.p.x() += 0.2 * std::sin(1e-3 * k);
      target.R = Eigen::AngleAxisd(0.3 * std::sin(2e-3 * k), Vector3::UnitX()).toRotationMatrix() *
                 start.R;
      if (!seiko.setObjectTarget(target).ok()) ++refused;
      if (k == 5000 && !seiko.setObjectModel(heavier).ok()) ++refused;
      if (k == 3000 && !seiko.setConfig(budgeted).ok()) ++refused;
      if (k == 6000 && !seiko.setConfig(timed).ok()) ++refused;
      if (k == 7000 && !seiko.setConfig(seiko.config()).ok()) ++refused;
      if (k == 8000 && !seiko.setObjectModel(too_heavy).ok()) ++refused;
      if (k == 9000 && !seiko.setObjectModel(heavier).ok()) ++refused;
      const SeikoOutput& o = seiko.step();
      if (o.success) ++ok;
      if (o.soft) ++soft;
      if (o.sqp_iterations > 1) ++several;
      if (o.sqp_stop == SqpStop::kTimeBudget) ++budget_stops;
      if (k % 1000 == 0) {
        char text[96];
        const GraspVerdict v = seiko.checkGrasp();
        describe(v, text, sizeof text);
        if (v.holdable()) ++holdable;
      }
    }
    allocations = scope.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(refused, 0);
  EXPECT_EQ(ok, 10000);
  EXPECT_EQ(holdable, 9);  // not at k = 8000
  EXPECT_GT(soft, 900) << "the soft fallback planned the too heavy object";
  EXPECT_GT(several, 1000) << "the budgeted cycles ran several SQP iterations";
  EXPECT_GT(budget_stops, 1000) << "the time budget stopped the iterations";
}

}  // namespace
}  // namespace bimanual::seiko
