// Goldfarb-Idnani solver: hand-checked problems, KKT on random problems of several sizes, failure
// statuses, warm start and the zero-allocation guarantee.
#include "bimanual/control/qp/qp_solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>

#include "bimanual/firmware/alloc_probe/alloc_probe.hpp"
#include "random_qp.hpp"

namespace bimanual::qp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using testing::kktResiduals;
using testing::randomFeasibleQp;

using Seiko = Problem<26, 12, 92>;
using SeikoSolver = Solver<26, 12, 92>;

TEST(QpSolver, StatusNames) {
  EXPECT_STREQ(toString(Status::kOptimal), "optimal");
  EXPECT_STREQ(toString(Status::kInfeasible), "infeasible");
  EXPECT_STREQ(toString(Status::kIterationLimit), "iteration_limit");
  EXPECT_STREQ(toString(Status::kNumericalFailure), "numerical_failure");
}

// min 1/2 |x|^2 - x1 - x2  s.t.  x1 + x2 <= 1,  x1 - x2 = 0.2  ->  x = (0.6, 0.4).
TEST(QpSolver, HandCheckedProblem) {
  Problem<2, 1, 1> p;
  p.H.setIdentity();
  p.g << -1, -1;
  p.A_eq << 1, -1;
  p.b_eq << 0.2;
  p.C << 1, 1;
  p.lb << -kInf;
  p.ub << 1;
  Solver<2, 1, 1> s;
  Eigen::Vector2d x;
  ASSERT_EQ(s.solve(p, x), Status::kOptimal);
  EXPECT_NEAR(x(0), 0.6, 1e-14);
  EXPECT_NEAR(x(1), 0.4, 1e-14);
  EXPECT_EQ(s.numActive(), 2);
  ASSERT_EQ(s.numActiveInequalities(), 1);
  EXPECT_EQ(s.activeSet().rows[0].row, 0);
  EXPECT_EQ(s.activeSet().rows[0].side, Bound::kUpper);
  EXPECT_GT(s.ineqMultipliers()(0), 0.0);  // upper bound active -> positive
  EXPECT_LT(kktResiduals(p, x, s.eqMultipliers(), s.ineqMultipliers()).worst(), 1e-14);

  // The same row as a lower bound: x1 + x2 >= 3 -> x = (1.6, 1.4), negative multiplier.
  p.lb << 3;
  p.ub << kInf;
  ASSERT_EQ(s.solve(p, x), Status::kOptimal);
  EXPECT_NEAR(x(0), 1.6, 1e-14);
  EXPECT_NEAR(x(1), 1.4, 1e-14);
  EXPECT_EQ(s.activeSet().rows[0].side, Bound::kLower);
  EXPECT_LT(s.ineqMultipliers()(0), 0.0);
}

TEST(QpSolver, UnconstrainedMinimumWhenNothingBinds) {
  Problem<3, 0, 2> p;
  p.H = Eigen::Vector3d(2, 3, 4).asDiagonal();
  p.g << -2, -3, -4;  // minimum at (1, 1, 1)
  p.C << 1, 0, 0, 0, 1, 1;
  p.lb << -kInf, 0;
  p.ub << 5, kInf;
  Solver<3, 0, 2> s;
  Eigen::Vector3d x;
  ASSERT_EQ(s.solve(p, x), Status::kOptimal);
  EXPECT_LT((x - Eigen::Vector3d::Ones()).norm(), 1e-14);
  EXPECT_EQ(s.numActive(), 0);
}

TEST(QpSolver, RowsWithBothBoundsInfiniteAreIgnored) {
  Problem<2, 0, 2> p;
  p.H.setIdentity();
  p.g << -1, -1;
  p.C << 1, 0, 0, 1;
  p.lb << -kInf, -kInf;
  p.ub << kInf, 0.5;
  Solver<2, 0, 2> s;
  Eigen::Vector2d x;
  ASSERT_EQ(s.solve(p, x), Status::kOptimal);
  EXPECT_NEAR(x(0), 1.0, 1e-14);
  EXPECT_NEAR(x(1), 0.5, 1e-14);
  EXPECT_EQ(s.ineqMultipliers()(0), 0.0);
}

// lb == ub rows are equalities: they hold exactly and their multiplier takes either sign.
TEST(QpSolver, EqualBoundsActAsEquality) {
  Problem<2, 0, 2> p;
  p.H.setIdentity();
  p.g << -1, -1;
  p.C << 1, 0, 0, 1;
  p.lb << 2, 0.25;
  p.ub << 2, 0.25;
  Solver<2, 0, 2> s;
  Eigen::Vector2d x;
  ASSERT_EQ(s.solve(p, x), Status::kOptimal);
  EXPECT_NEAR(x(0), 2.0, 1e-15);
  EXPECT_NEAR(x(1), 0.25, 1e-15);
  // H x + g + C^T z = 0: z = (-1, 0.75); x1 is held up from 1 to 2, x2 down from 1 to 0.25.
  EXPECT_NEAR(s.ineqMultipliers()(0), -1.0, 1e-15);
  EXPECT_NEAR(s.ineqMultipliers()(1), 0.75, 1e-15);
  EXPECT_EQ(s.activeSet().rows[0].side, Bound::kEquality);
}

template <int N, int ME, int MI>
void checkRandomKkt(int count, std::uint64_t seed, double min_mean_active) {
  std::mt19937_64 rng(seed);
  auto p = std::make_unique<Problem<N, ME, MI>>();
  auto s = std::make_unique<Solver<N, ME, MI>>();
  Eigen::Matrix<double, N, 1> x;
  double active = 0.0, worst = 0.0;
  for (int k = 0; k < count; ++k) {
    randomFeasibleQp(rng, *p);
    ASSERT_EQ(s->solve(*p, x), Status::kOptimal) << "problem " << k;
    const auto kkt = kktResiduals(*p, x, s->eqMultipliers(), s->ineqMultipliers());
    worst = std::max(worst, kkt.worst());
    ASSERT_LT(kkt.stationarity, 1e-8) << "problem " << k;
    ASSERT_LT(kkt.primal, 1e-8) << "problem " << k;
    ASSERT_LT(kkt.complementarity, 1e-8) << "problem " << k;
    ASSERT_EQ(kkt.dual_sign, 0.0) << "problem " << k;
    active += s->numActiveInequalities();
  }
  active /= count;
  EXPECT_GE(active, min_mean_active) << "generator should produce problems with many active rows";
  std::printf("size %d/%d/%d: mean active inequalities %.1f, worst KKT residual %.2e\n", N, ME, MI,
              active, worst);
}

TEST(QpSolver, RandomSeikoSizedProblemsSatisfyKkt) { checkRandomKkt<26, 12, 92>(500, 1, 6.0); }
TEST(QpSolver, RandomSmallProblemsSatisfyKkt) { checkRandomKkt<8, 2, 20>(500, 2, 2.0); }
TEST(QpSolver, RandomProblemsWithoutEqualitiesSatisfyKkt) {
  checkRandomKkt<10, 0, 15>(500, 3, 2.0);
}

TEST(QpSolver, ContradictoryBoundsAreInfeasible) {
  std::mt19937_64 rng(4);
  auto p = std::make_unique<Seiko>();
  randomFeasibleQp(rng, *p);
  p->lb(40) = 1.0;
  p->ub(40) = 0.5;
  SeikoSolver s;
  Eigen::Matrix<double, 26, 1> x;
  EXPECT_EQ(s.solve(*p, x), Status::kInfeasible);
  EXPECT_TRUE(x.isZero(0.0));
}

TEST(QpSolver, InconsistentEqualitiesAreInfeasible) {
  std::mt19937_64 rng(5);
  auto p = std::make_unique<Seiko>();
  randomFeasibleQp(rng, *p);
  p->A_eq.row(3) = p->A_eq.row(1);
  p->b_eq(3) = p->b_eq(1) + 1.0;
  SeikoSolver s;
  Eigen::Matrix<double, 26, 1> x;
  EXPECT_EQ(s.solve(*p, x), Status::kInfeasible);
  EXPECT_TRUE(x.allFinite());

  // Redundant (consistent) duplicated equalities are fine.
  p->b_eq(3) = p->b_eq(1);
  EXPECT_EQ(s.solve(*p, x), Status::kOptimal);
}

// Rows that are each satisfiable but not together: row 2 = row 0 + row 1 with incompatible bounds.
TEST(QpSolver, JointlyInfeasibleRowsAreInfeasible) {
  std::mt19937_64 rng(6);
  auto p = std::make_unique<Seiko>();
  randomFeasibleQp(rng, *p);
  p->C.row(52) = p->C.row(50) + p->C.row(51);
  p->lb(50) = 1.0;
  p->ub(50) = kInf;
  p->lb(51) = 1.0;
  p->ub(51) = kInf;
  p->lb(52) = -kInf;
  p->ub(52) = 1.5;
  SeikoSolver s;
  Eigen::Matrix<double, 26, 1> x;
  EXPECT_EQ(s.solve(*p, x), Status::kInfeasible);
  EXPECT_TRUE(x.isZero(0.0));
}

TEST(QpSolver, NonFiniteDataIsNumericalFailure) {
  std::mt19937_64 rng(7);
  auto p = std::make_unique<Seiko>();
  randomFeasibleQp(rng, *p);
  const Seiko good = *p;
  SeikoSolver s;
  Eigen::Matrix<double, 26, 1> x;
  p->H(3, 4) = kNaN;
  EXPECT_EQ(s.solve(*p, x), Status::kNumericalFailure);
  EXPECT_TRUE(x.isZero(0.0));
  *p = good;
  p->g(0) = kNaN;
  x.setConstant(kNaN);
  EXPECT_EQ(s.solve(*p, x), Status::kNumericalFailure);
  EXPECT_TRUE(x.isZero(0.0));
  *p = good;
  p->g(0) = kInf;
  EXPECT_EQ(s.solveWarm(*p, x), Status::kNumericalFailure);
  EXPECT_TRUE(x.isZero(0.0));
  *p = good;
  p->C(5, 5) = kInf;
  EXPECT_EQ(s.solve(*p, x), Status::kNumericalFailure);
  *p = good;
  p->ub(7) = kNaN;
  EXPECT_EQ(s.solve(*p, x), Status::kNumericalFailure);
  *p = good;
  p->b_eq(2) = kNaN;
  EXPECT_EQ(s.solve(*p, x), Status::kNumericalFailure);
  *p = good;
  EXPECT_EQ(s.solve(*p, x), Status::kOptimal);
}

TEST(QpSolver, NonPositiveDefiniteHessianIsNumericalFailure) {
  std::mt19937_64 rng(8);
  auto p = std::make_unique<Seiko>();
  randomFeasibleQp(rng, *p);
  SeikoSolver s;
  Eigen::Matrix<double, 26, 1> x;
  p->H.row(5).setZero();
  p->H.col(5).setZero();  // singular
  EXPECT_EQ(s.solve(*p, x), Status::kNumericalFailure);
  EXPECT_TRUE(x.isZero(0.0));
  p->H(5, 5) = -1.0;  // indefinite
  EXPECT_EQ(s.solve(*p, x), Status::kNumericalFailure);
  EXPECT_TRUE(x.isZero(0.0));
}

TEST(QpSolver, IterationCapGivesIterationLimitAndFiniteOutput) {
  std::mt19937_64 rng(9);
  auto p = std::make_unique<Seiko>();
  randomFeasibleQp(rng, *p);
  SeikoSolver::Settings settings;
  SeikoSolver full;
  Eigen::Matrix<double, 26, 1> x;
  ASSERT_EQ(full.solve(*p, x), Status::kOptimal);
  ASSERT_GT(full.iterations(), 14);
  settings.max_iterations = 14;  // equalities take 12 + 2 (lb == ub rows) steps
  SeikoSolver capped(settings);
  x.setConstant(kNaN);
  EXPECT_EQ(capped.solve(*p, x), Status::kIterationLimit);
  EXPECT_TRUE(x.isZero(0.0));
  EXPECT_TRUE(capped.ineqMultipliers().isZero(0.0));
  settings.max_iterations = full.iterations();
  capped.setSettings(settings);
  EXPECT_EQ(capped.solve(*p, x), Status::kOptimal);
}

// A sequence of slightly perturbed problems (as in consecutive control cycles): warm gives the cold
// solutions and fewer Goldfarb-Idnani steps.
TEST(QpSolver, WarmStartMatchesColdWithFewerIterations) {
  std::mt19937_64 rng(10);
  std::normal_distribution<double> noise(0.0, 1.0);
  auto base = std::make_unique<Seiko>();
  auto p = std::make_unique<Seiko>();
  SeikoSolver cold, warm;
  Eigen::Matrix<double, 26, 1> xc, xw;
  long cold_iterations = 0, warm_iterations = 0;
  int warm_started = 0, solves = 0;
  for (int seq = 0; seq < 20; ++seq) {
    randomFeasibleQp(rng, *base);
    warm.resetWarmStart();
    for (int k = 0; k < 50; ++k) {
      *p = *base;
      const double eps = 1e-3 * k;
      for (int i = 0; i < 26; ++i) p->g(i) += eps * std::sin(0.3 * k + i);
      for (int i = 0; i < 12; ++i) p->b_eq(i) += 0.1 * eps * std::cos(0.2 * k + i);
      for (int i = 0; i < 92; ++i) {
        const double shift = 0.2 * eps * std::sin(0.1 * k + 2 * i);
        p->lb(i) += shift;
        p->ub(i) += shift;
      }
      for (int i = 0; i < 26; ++i) p->C(i, i) += eps * 0.01;
      ASSERT_EQ(cold.solve(*p, xc), Status::kOptimal);
      ASSERT_EQ(warm.solveWarm(*p, xw), Status::kOptimal);
      EXPECT_LT((xc - xw).lpNorm<Eigen::Infinity>(), 1e-9) << "seq " << seq << " k " << k;
      cold_iterations += cold.iterations();
      warm_iterations += warm.iterations();
      warm_started += warm.warmStarted() ? 1 : 0;
      ++solves;
    }
  }
  std::printf("mean iterations: cold %.2f, warm %.2f; warm-started %d of %d\n",
              double(cold_iterations) / solves, double(warm_iterations) / solves, warm_started,
              solves);
  EXPECT_LT(warm_iterations * 2, cold_iterations);
  EXPECT_GT(warm_started, solves * 9 / 10);
}

TEST(QpSolver, WarmStartFromUnrelatedHintStillSolves) {
  std::mt19937_64 rng(11);
  auto p = std::make_unique<Seiko>();
  SeikoSolver cold, warm;
  Eigen::Matrix<double, 26, 1> xc, xw;
  for (int k = 0; k < 200; ++k) {
    randomFeasibleQp(rng, *p);  // every problem unrelated to the previous one
    ASSERT_EQ(cold.solve(*p, xc), Status::kOptimal);
    ASSERT_EQ(warm.solveWarm(*p, xw), Status::kOptimal);
    EXPECT_LT((xc - xw).lpNorm<Eigen::Infinity>(), 1e-8);
    const auto kkt = kktResiduals(*p, xw, warm.eqMultipliers(), warm.ineqMultipliers());
    EXPECT_LT(kkt.worst(), 1e-8);
  }
}

TEST(QpSolver, SolvesAllocateNothing) {
  std::mt19937_64 rng(12);
  constexpr int kProblems = 20;
  std::vector<Seiko> problems(kProblems);
  for (auto& p : problems) randomFeasibleQp(rng, p);
  problems[3].g(0) = kNaN;  // failure paths must not allocate either
  problems[7].lb(9) = problems[7].ub(9) + 1.0;
  auto s = std::make_unique<SeikoSolver>();
  Eigen::Matrix<double, 26, 1> x;
  int optimal = 0;
  {
    rt::AllocationScope scope;
    for (int k = 0; k < 10000; ++k) {
      const Seiko& p = problems[k % kProblems];
      const Status st = (k % 2 == 0) ? s->solve(p, x) : s->solveWarm(p, x);
      optimal += st == Status::kOptimal ? 1 : 0;
    }
    EXPECT_EQ(scope.count(), 0u);
  }
  EXPECT_TRUE(rt::allocationProbeActive());
  EXPECT_EQ(optimal, 10000 - 2 * 10000 / kProblems);
}

}  // namespace
}  // namespace bimanual::qp
