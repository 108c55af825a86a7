// Validation against an independent solver: every problem is written to a QP file, solved by
// tests/control/qp/cvxopt_oracle.py (python3-cvxopt under Debian's /usr/bin/python3) at test time,
// and the solutions compared with ours. Nothing pre-computed is committed.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "bimanual/control/qp/qp_solver.hpp"
#include "bimanual/host_tools/qp_file/qp_file.hpp"
#include "random_qp.hpp"
#include "temp_dir.hpp"
#include "test_paths.hpp"

namespace bimanual::qp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Writes the problems, runs the oracle, returns its solution records (one per problem).
template <int N, int ME, int MI>
std::vector<SolutionRecord> runCvxopt(const std::vector<Problem<N, ME, MI>>& problems,
                                      const std::string& name) {
  test::TempDir dir("qp_cvxopt");
  const std::string in = dir.file(name + ".qp"), out = dir.file(name + ".sol");
  {
    std::ofstream f(in);
    for (const auto& p : problems) EXPECT_TRUE(writeProblem(f, p));
  }
  const std::string cmd = "/usr/bin/python3 " +
                          test::sourcePath("tests/control/qp/cvxopt_oracle.py") + " " + in + " " +
                          out;
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(rc, 0) << cmd;
  std::vector<SolutionRecord> records;
  EXPECT_NO_THROW(records = readSolutionsFile(out));
  EXPECT_EQ(records.size(), problems.size());
  if (std::getenv("BIMANUAL_KEEP_QP_FILES") != nullptr) {  // set it to inspect a failure
    dir.keep();
    std::printf("kept %s and %s\n", in.c_str(), out.c_str());
  }
  return records;
}

template <int N, int ME, int MI>
void compareRandomWithCvxopt(int count, std::uint64_t seed, const std::string& name) {
  std::mt19937_64 rng(seed);
  std::vector<Problem<N, ME, MI>> problems(count);
  for (auto& p : problems) testing::randomFeasibleQp(rng, p);
  const auto records = runCvxopt(problems, name);
  ASSERT_EQ(records.size(), problems.size());
  auto solver = std::make_unique<Solver<N, ME, MI>>();
  Eigen::Matrix<double, N, 1> x;
  double worst_diff = 0.0, worst_kkt = 0.0, worst_loose = 0.0;
  int loose = 0;
  for (int k = 0; k < count; ++k) {
    ASSERT_EQ(solver->solve(problems[k], x), Status::kOptimal) << "problem " << k;
    const auto kkt =
        testing::kktResiduals(problems[k], x, solver->eqMultipliers(), solver->ineqMultipliers());
    EXPECT_LT(kkt.stationarity, 1e-8) << "problem " << k;
    EXPECT_LT(kkt.primal, 1e-8) << "problem " << k;
    EXPECT_LT(kkt.complementarity, 1e-8) << "problem " << k;
    EXPECT_EQ(kkt.dual_sign, 0.0) << "problem " << k;
    worst_kkt = std::max(worst_kkt, kkt.worst());
    ASSERT_EQ(records[k].x.size(), N) << "cvxopt status " << records[k].status;
    const double diff = (records[k].x - x).template lpNorm<Eigen::Infinity>();
    if (records[k].status == "optimal") {
      EXPECT_LT(diff, 1e-6) << "problem " << k;
      worst_diff = std::max(worst_diff, diff);
    } else {
      // cvxopt stalled short of 1e-10 and certified only 1e-9: its solution is
      // less accurate, ours is certified by the KKT residuals above. Still close, and rare.
      ASSERT_EQ(records[k].status, "optimal_loose") << "cvxopt on problem " << k;
      EXPECT_LT(diff, 1e-4) << "problem " << k;
      worst_loose = std::max(worst_loose, diff);
      ++loose;
    }
  }
  std::printf(
      "%d problems %d/%d/%d: worst |x - x_cvxopt|_inf %.2e (cvxopt at <= 1e-10), worst KKT "
      "residual "
      "%.2e; %d problems where cvxopt converged only at 1e-9 (worst diff %.2e)\n",
      count, N, ME, MI, worst_diff, worst_kkt, loose, worst_loose);
  EXPECT_LE(loose, count / 20) << "the oracle must certify most problems at <= 1e-10";
}

TEST(QpCvxopt, SeikoSizedRandomProblemsAgree) {
  compareRandomWithCvxopt<26, 12, 92>(500, 101, "seiko");
}

TEST(QpCvxopt, SmallRandomProblemsAgree) { compareRandomWithCvxopt<8, 2, 20>(200, 102, "small"); }

// QPs recorded from a SEIKO run (tests/data/qp/seiko_recorded.qp, written by SEIKO's recording
// option): the file must exist; a missing file fails the test.
TEST(QpCvxopt, RecordedSeikoProblemsAgree) {
  const std::vector<DynamicProblem> dynamic = readQpFile(test::dataPath("qp/seiko_recorded.qp"));
  ASSERT_GE(dynamic.size(), 100u);
  using P = Problem<26, 12, 62>;
  std::vector<P> problems(dynamic.size());
  for (std::size_t k = 0; k < dynamic.size(); ++k) toFixed(dynamic[k], problems[k]);
  const auto records = runCvxopt(problems, "recorded");
  ASSERT_EQ(records.size(), problems.size());
  auto solver = std::make_unique<Solver<26, 12, 62>>();
  Eigen::Matrix<double, 26, 1> x;
  double worst_diff = 0.0, worst_kkt = 0.0;
  int loose = 0;
  for (std::size_t k = 0; k < problems.size(); ++k) {
    ASSERT_EQ(solver->solve(problems[k], x), Status::kOptimal) << "problem " << k;
    const auto kkt =
        testing::kktResiduals(problems[k], x, solver->eqMultipliers(), solver->ineqMultipliers());
    EXPECT_LT(kkt.stationarity, 1e-8) << "problem " << k;
    EXPECT_LT(kkt.primal, 1e-8) << "problem " << k;
    EXPECT_LT(kkt.complementarity, 1e-8) << "problem " << k;
    EXPECT_EQ(kkt.dual_sign, 0.0) << "problem " << k;
    worst_kkt = std::max(worst_kkt, kkt.worst());
    ASSERT_EQ(records[k].x.size(), 26) << "cvxopt status " << records[k].status;
    const double diff = (records[k].x - x).lpNorm<Eigen::Infinity>();
    if (records[k].status == "optimal") {
      EXPECT_LT(diff, 1e-6) << "problem " << k;
      worst_diff = std::max(worst_diff, diff);
    } else {
      ASSERT_EQ(records[k].status, "optimal_loose") << "cvxopt on problem " << k;
      EXPECT_LT(diff, 1e-4) << "problem " << k;
      ++loose;
    }
  }
  std::printf(
      "%zu recorded SEIKO QPs: worst |x - x_cvxopt|_inf %.2e, worst KKT residual %.2e, "
      "%d where cvxopt converged only at 1e-9\n",
      problems.size(), worst_diff, worst_kkt, loose);
  EXPECT_LE(loose, static_cast<int>(problems.size()) / 20);
}

// Infeasible problems of several kinds: we say kInfeasible, and so does the oracle.
TEST(QpCvxopt, InfeasibleProblemsAgree) {
  using P = Problem<26, 12, 92>;
  std::mt19937_64 rng(103);
  std::vector<P> problems;
  std::vector<std::string> kinds;
  for (int k = 0; k < 5; ++k) {
    P p;
    testing::randomFeasibleQp(rng, p);
    P q = p;  // contradictory bounds on one row
    q.lb(30 + k) = q.ub(30 + k) + 0.1;
    problems.push_back(q);
    kinds.push_back("contradictory bounds");
    q = p;  // inconsistent equalities
    q.A_eq.row(5) = q.A_eq.row(2);
    q.b_eq(5) = q.b_eq(2) + 0.5;
    problems.push_back(q);
    kinds.push_back("inconsistent equalities");
    q = p;  // rows each satisfiable, jointly not: C_60 = C_50 + C_51, bounds exclude the sum
    q.C.row(60) = q.C.row(50) + q.C.row(51);
    q.lb(50) = 1.0, q.ub(50) = kInf;
    q.lb(51) = 1.0, q.ub(51) = 2.0;
    q.lb(60) = -kInf, q.ub(60) = 1.5;
    problems.push_back(q);
    kinds.push_back("jointly infeasible rows");
    q = p;  // an inequality row that contradicts an equality
    q.C.row(70) = q.A_eq.row(0);
    q.lb(70) = q.b_eq(0) + 0.2, q.ub(70) = kInf;
    problems.push_back(q);
    kinds.push_back("inequality against equality");
  }
  const auto records = runCvxopt(problems, "infeasible");
  ASSERT_EQ(records.size(), problems.size());
  auto solver = std::make_unique<Solver<26, 12, 92>>();
  Eigen::Matrix<double, 26, 1> x;
  for (std::size_t k = 0; k < problems.size(); ++k) {
    EXPECT_EQ(solver->solve(problems[k], x), Status::kInfeasible) << kinds[k];
    EXPECT_TRUE(x.allFinite());
    EXPECT_EQ(records[k].status, "infeasible") << "cvxopt on " << kinds[k];
  }
}

}  // namespace
}  // namespace bimanual::qp
