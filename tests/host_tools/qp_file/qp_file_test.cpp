// QP file format: exact round trip, several problems per file, fixed-size loading, and malformed
// input reported with the line number.
#include "bimanual/host_tools/qp_file/qp_file.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <limits>
#include <memory>
#include <random>
#include <sstream>

#include "bimanual/firmware/alloc_probe/alloc_probe.hpp"
#include "error_of.hpp"
#include "random_qp.hpp"
#include "temp_dir.hpp"

namespace bimanual::qp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

template <int N, int ME, int MI>
void expectSame(const Problem<N, ME, MI>& a, const Problem<N, ME, MI>& b) {
  // Bit-exact: %.17g round-trips doubles, and inf compares equal to inf.
  EXPECT_TRUE((a.H.array() == b.H.array()).all());
  EXPECT_TRUE((a.g.array() == b.g.array()).all());
  EXPECT_TRUE((a.A_eq.array() == b.A_eq.array()).all());
  EXPECT_TRUE((a.b_eq.array() == b.b_eq.array()).all());
  EXPECT_TRUE((a.C.array() == b.C.array()).all());
  EXPECT_TRUE((a.lb.array() == b.lb.array()).all());
  EXPECT_TRUE((a.ub.array() == b.ub.array()).all());
}

TEST(QpFile, RoundTripIsExactForSeveralSizes) {
  std::mt19937_64 rng(1);
  auto a = std::make_unique<Problem<26, 12, 92>>();
  auto a2 = std::make_unique<Problem<26, 12, 92>>();
  Problem<3, 0, 2> b, b2;
  testing::randomFeasibleQp(rng, *a);
  a->g(0) = 1.0 / 3.0;
  a->C(0, 0) = 1e-300;
  a->lb(1) = -kInf;
  a->ub(2) = kInf;
  testing::randomFeasibleQp(rng, b);
  std::stringstream s;
  ASSERT_TRUE(writeProblem(s, *a, "seiko cycle 1"));
  ASSERT_TRUE(writeProblem(s, b));
  ASSERT_TRUE(writeProblem(s, *a));
  QpReader reader(s, "mem");
  DynamicProblem d;
  ASSERT_TRUE(reader.next(d));
  toFixed(d, *a2);
  expectSame(*a, *a2);
  ASSERT_TRUE(reader.next(d));
  EXPECT_EQ(bimanual::test::errorOf([&] { toFixed(d, *a2); }),
            "problem has sizes 3/0/2, expected 26/12/92");
  toFixed(d, b2);
  expectSame(b, b2);
  ASSERT_TRUE(reader.next(d));
  EXPECT_FALSE(reader.next(d));
}

TEST(QpFile, FileAndStreamWritersAgreeAndFormatIsAsDocumented) {
  Problem<2, 1, 1> p;
  p.H << 2, 0.5, 0.5, 1;
  p.g << 0.1, -3;
  p.A_eq << 1, 1;
  p.b_eq << 1;
  p.C << 1, -1;
  p.lb << -kInf;
  p.ub << kInf;
  std::stringstream s;
  ASSERT_TRUE(writeProblem(s, p));
  EXPECT_EQ(s.str(),
            "qp 2 1 1\nH 2 0.5\nH 0.5 1\ng 0.10000000000000001 -3\nA_eq 1 1\nb_eq 1\nC 1 -1\n"
            "lb -inf\nub inf\n");
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  ASSERT_TRUE(writeProblem(f, p));
  std::rewind(f);
  char buffer[512] = {};
  const std::size_t n = std::fread(buffer, 1, sizeof(buffer) - 1, f);
  std::fclose(f);
  EXPECT_EQ(std::string(buffer, n), s.str());
}

// SEIKO's recording option writes from the control loop: the writer itself must not allocate.
TEST(QpFile, FixedSizeWriterToFileAllocatesNothing) {
  std::mt19937_64 rng(2);
  auto p = std::make_unique<Problem<26, 12, 92>>();
  testing::randomFeasibleQp(rng, *p);
  std::FILE* f = std::fopen("/dev/null", "w");
  ASSERT_NE(f, nullptr);
  ASSERT_TRUE(writeProblem(f, *p));  // first write lets stdio set up its buffer
  {
    rt::AllocationScope scope;
    for (int k = 0; k < 100; ++k) writeProblem(f, *p, "cycle");
    EXPECT_EQ(scope.count(), 0u);
  }
  std::fclose(f);
}

TEST(QpFile, CommentsBlankLinesAndSpellingsOfNumbersAreAccepted) {
  std::stringstream s(
      "# recorded by a test\n\nqp 1 0 1\n  H   4\n# between rows\ng "
      "-2\nA_eq_unused_tag_is_not_read\n");
  // ME = 0: the A_eq block is empty, so the next line must be b_eq.
  QpReader reader(s, "x.qp");
  DynamicProblem d;
  EXPECT_EQ(bimanual::test::errorOf([&] { reader.next(d); }),
            "x.qp:7: expected a 'b_eq' row, found 'A_eq_unused_tag_is_not_read'");

  std::stringstream ok("qp 1 0 1\nH +4e0\ng -2\nb_eq\nC 1\nlb -Infinity\nub INF\n");
  QpReader r2(ok, "ok.qp");
  ASSERT_TRUE(r2.next(d));
  EXPECT_EQ(d.H(0, 0), 4.0);
  EXPECT_EQ(d.lb(0), -kInf);
  EXPECT_EQ(d.ub(0), kInf);
}

// The reader's error for `text` ("" when every problem in it reads).
std::string readError(const std::string& text) {
  std::stringstream s(text);
  QpReader reader(s, "bad.qp");
  DynamicProblem d;
  try {
    while (reader.next(d)) {
    }
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(QpFile, MalformedFilesNameTheLine) {
  const std::string good = "qp 2 1 1\nH 1 0\nH 0 1\ng 0 0\nA_eq 1 1\nb_eq 1\nC 1 0\nlb 0\nub 1\n";
  EXPECT_EQ(readError(good), "");
  EXPECT_EQ(readError("problem 2 1 1\n"),
            "bad.qp:1: expected a header 'qp N ME MI', found 'problem'");
  EXPECT_EQ(readError("qp 2 1\n"), "bad.qp:1: header must be 'qp N ME MI' with three integers");
  EXPECT_EQ(readError("qp 2 x 1\n"), "bad.qp:1: header must be 'qp N ME MI' with three integers");
  EXPECT_EQ(readError("qp 0 1 1\n"),
            "bad.qp:1: sizes out of range in header (need N > 0, ME >= 0, MI >= 0)");
  // Found by fuzz_qp_file: a header allocated 34 GB before its first row was read.
  EXPECT_EQ(readError("qp 065000 0 0\n-1b\n"),
            "bad.qp:1: header 'qp 65000 0 0' needs N*(N+ME+MI) = 4225000000 numbers, at most "
            "10000000 (80 MB)");
  EXPECT_EQ(readError("qp 1 2147483647 2147483647\n"),
            "bad.qp:1: header 'qp 1 2147483647 2147483647' needs N*(N+ME+MI) = 4294967295 "
            "numbers, at most 10000000 (80 MB)");
  EXPECT_EQ(readError("qp 2 1 1\nH 1 0\nH 0\n"), "bad.qp:3: 'H' row needs 2 numbers, found 1");
  EXPECT_EQ(readError("qp 2 1 1\nH 1 0\nH 0 1\ng 0 zero\n"),
            "bad.qp:4: 'g' entry 2 is not a number: 'zero'");
  EXPECT_EQ(readError("qp 2 1 1\nH 1 0\nH 0 1\ng 0 0\nA_eq 1 1\nb_eq 1\nC 1 0\nlb 0\n"),
            "bad.qp:9: unexpected end of file, expected a 'ub' row");
  EXPECT_EQ(readError("qp 2 1 1\nH 1 0\nH 0 1\ng 0 0\nC 1 1\n"),
            "bad.qp:5: expected a 'A_eq' row, found 'C'");
  EXPECT_EQ(readError(good + "\n# second\nqp 2 1 1\nH 1 0\nH 0 1\ng 0 0.5.5\n"),
            "bad.qp:15: 'g' entry 2 is not a number: '0.5.5'");
  EXPECT_EQ(readError("qp 2 1 1\nH 1 0\nH 0 1\ng 0 0\nA_eq 1 1\nb_eq 1\nC 1 0\nlb 0 0\n"),
            "bad.qp:8: 'lb' row needs 1 numbers, found 2");
}

TEST(QpFile, MissingFileIsReported) {
  EXPECT_EQ(bimanual::test::errorOf([] { (void)readQpFile("/nonexistent/file.qp"); }),
            "/nonexistent/file.qp: cannot open");
}

TEST(QpFile, SolutionsRoundTrip) {
  const test::TempDir dir("qp_file");
  const std::string path = dir.file("qp_file_test.sol");
  std::FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  const double x[3] = {1.0 / 3.0, -kInf, 2e-310};
  ASSERT_TRUE(writeSolution(f, "optimal", x, 3));
  ASSERT_TRUE(writeSolution(f, "infeasible", x, 0));
  std::fclose(f);
  const std::vector<SolutionRecord> records = readSolutionsFile(path);
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0].status, "optimal");
  ASSERT_EQ(records[0].x.size(), 3);
  EXPECT_EQ(records[0].x(0), x[0]);
  EXPECT_EQ(records[0].x(1), x[1]);
  EXPECT_EQ(records[0].x(2), x[2]);
  EXPECT_EQ(records[1].status, "infeasible");
  EXPECT_EQ(records[1].x.size(), 0);
}

}  // namespace
}  // namespace bimanual::qp
