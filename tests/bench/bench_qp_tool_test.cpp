// bench_qp as a tool: --generate reproduces the in-process generator, --solutions matches the
// in-process solver, unsupported sizes and missing files fail with a message. Nothing is timed.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>

#include "bimanual/control/qp/qp_solver.hpp"
#include "bimanual/host_tools/qp_file/qp_file.hpp"
#include "process_helpers.hpp"
#include "random_qp.hpp"
#include "temp_dir.hpp"
#include "test_paths.hpp"

namespace bimanual::qp {
namespace {

// Runs a command, returns its exit status and its combined output.
int runCommand(const std::string& cmd, std::string& output) {
  return test::runCommand(cmd + " 2>&1", output);
}

const std::string kExe = BENCH_QP_EXE;

TEST(BenchQpTool, GeneratedFileReplaysWithSolutionsMatchingTheSolver) {
  const test::TempDir dir("bench_qp_tool");
  const std::string qp = dir.file("bench_qp_tool.qp");
  const std::string sol = dir.file("bench_qp_tool.sol");
  std::string out;
  ASSERT_EQ(runCommand(kExe + " --generate " + qp + " --count 40 --seed 7", out), 0) << out;
  ASSERT_EQ(runCommand(kExe + " " + qp + " --solutions " + sol + " --repeat 2", out), 0) << out;
  EXPECT_NE(out.find("40 problems of size 26/12/92, repeat 2"), std::string::npos) << out;
  EXPECT_NE(out.find("cold"), std::string::npos) << out;
  EXPECT_NE(out.find("warm"), std::string::npos) << out;
  EXPECT_NE(out.find("p99 [us]"), std::string::npos) << out;

  const std::vector<DynamicProblem> problems = readQpFile(qp);
  const std::vector<SolutionRecord> solutions = readSolutionsFile(sol);
  ASSERT_EQ(problems.size(), 40u);
  ASSERT_EQ(solutions.size(), 40u);

  std::mt19937_64 rng(7);
  auto expected = std::make_unique<Problem<26, 12, 92>>();
  auto p = std::make_unique<Problem<26, 12, 92>>();
  Solver<26, 12, 92> solver;
  Eigen::Matrix<double, 26, 1> x;
  for (std::size_t k = 0; k < problems.size(); ++k) {
    testing::randomFeasibleQp(rng, *expected);
    toFixed(problems[k], *p);
    EXPECT_TRUE((p->H.array() == expected->H.array()).all()) << "problem " << k;
    EXPECT_TRUE((p->C.array() == expected->C.array()).all()) << "problem " << k;
    EXPECT_TRUE((p->ub.array() == expected->ub.array()).all()) << "problem " << k;
    const Status s = solver.solve(*p, x);
    EXPECT_EQ(solutions[k].status, toString(s)) << "problem " << k;
    ASSERT_EQ(solutions[k].x.size(), 26);
    EXPECT_LT((solutions[k].x - x).lpNorm<Eigen::Infinity>(), 1e-12) << "problem " << k;
  }
}

TEST(BenchQpTool, ReplaysTheRecordedSeikoProblems) {
  std::string out;
  const std::string file = test::dataPath("qp/seiko_recorded.qp");
  ASSERT_EQ(runCommand(kExe + " " + file + " --repeat 1", out), 0) << out;
  EXPECT_NE(out.find("of size 26/12/62"), std::string::npos) << out;
}

TEST(BenchQpTool, BadInputFailsWithAMessage) {
  const test::TempDir dir("bench_qp_tool");
  const std::string qp = dir.file("bench_qp_tool_bad.qp");
  std::FILE* f = std::fopen(qp.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs("qp 1 0 1\nH 1\ng 0\nb_eq\nC 1\nlb 0\nub 1\n", f);
  std::fclose(f);
  std::string out;
  EXPECT_EQ(runCommand(kExe + " " + qp, out), 1);
  EXPECT_NE(out.find("unsupported sizes 1/0/1"), std::string::npos) << out;

  f = std::fopen(qp.c_str(), "w");
  std::fputs("qp 1 0 1\nH 1\ng zero\n", f);
  std::fclose(f);
  EXPECT_EQ(runCommand(kExe + " " + qp, out), 1);
  EXPECT_NE(out.find(":3: 'g' entry 1 is not a number: 'zero'"), std::string::npos) << out;

  EXPECT_EQ(runCommand(kExe + " /nonexistent/x.qp", out), 1);
  EXPECT_NE(out.find("/nonexistent/x.qp: cannot open"), std::string::npos) << out;
  EXPECT_EQ(runCommand(kExe + " x.qp --repeat 0", out), 2);
  EXPECT_EQ(runCommand(kExe, out), 2);
  EXPECT_NE(out.find("usage: bench_qp FILE"), std::string::npos) << out;
}

}  // namespace
}  // namespace bimanual::qp
