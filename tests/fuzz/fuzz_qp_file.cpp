// libFuzzer target for the QP file reader (docs/qp_file_format.md).
// Properties: the reader never crashes, hangs or allocates beyond its size cap; every problem it
// accepts has consistent sizes and writes back to text that reads again to the same numbers,
// bit for bit (NaN to NaN); a refused file throws "fuzz.qp:<line>: what".
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "bimanual/host_tools/qp_file/qp_file.hpp"
#include "fuzz_property.hpp"

namespace fz = bimanual::test::fuzz;
namespace qp = bimanual::qp;

namespace {

constexpr const char* kSource = "fuzz.qp";

bool same(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    const double x = a.data()[i], y = b.data()[i];
    if (std::isnan(x) ? !std::isnan(y) : std::memcmp(&x, &y, sizeof x) != 0) return false;
  }
  return true;
}

void checkSizes(const qp::DynamicProblem& p) {
  const Eigen::Index n = p.vars();
  fz::require(n > 0 && p.H.rows() == n && p.H.cols() == n && p.A_eq.rows() == p.eqs() &&
                  p.A_eq.cols() == n && p.C.rows() == p.ineqs() && p.C.cols() == n &&
                  p.ub.size() == p.lb.size(),
              "an accepted problem has consistent sizes");
}

std::vector<qp::DynamicProblem> readAll(const std::string& text, const char* source) {
  std::istringstream in(text);
  qp::QpReader reader(in, source);
  std::vector<qp::DynamicProblem> problems;
  qp::DynamicProblem p;
  while (reader.next(p)) problems.push_back(p);
  return problems;
}

void roundTrip(const std::vector<qp::DynamicProblem>& problems) {
  std::ostringstream out;
  for (const qp::DynamicProblem& p : problems) {
    checkSizes(p);
    fz::require(qp::writeProblem(out, qp::viewOf(p)), "an accepted problem can be written");
  }
  const std::vector<qp::DynamicProblem> again = readAll(out.str(), "written.qp");  // fails loudly
  fz::require(again.size() == problems.size(), "what was written reads back as many problems");
  for (std::size_t i = 0; i < again.size(); ++i) {
    const qp::DynamicProblem &a = problems[i], &b = again[i];
    fz::require(same(a.H, b.H) && same(a.g, b.g) && same(a.A_eq, b.A_eq) && same(a.b_eq, b.b_eq) &&
                    same(a.C, b.C) && same(a.lb, b.lb) && same(a.ub, b.ub),
                "a problem written and read again keeps every number");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fz::expectAcceptOrError([&] { roundTrip(readAll(fz::text(data, size), kSource)); },
                          [&](const std::exception& e) {
                            fz::require(fz::startsWithSource(e.what(), kSource),
                                        "an error names the file and line", e.what());
                          });
  return 0;
}
