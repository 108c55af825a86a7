// The plain-text QP file format (docs/qp_file_format.md): problems one after another, each a header
// `qp N ME MI` followed by tagged rows `H`, `g`, `A_eq`, `b_eq`, `C`, `lb`, `ub`; numbers as %.17g,
// `inf` / `-inf` allowed.
//
// Writing does I/O: it is an offline / debug recording option (e.g. SEIKO's "record every QP"),
// never something to enable in a cycle that must meet real-time deadlines. The fixed-size writer
// itself does not allocate (it formats into a stack buffer), but the FILE* / stream may.
// Reading is tool and test code: it allocates and throws std::runtime_error on malformed input,
// naming the file and the line ("<source>:<line>: <what>").
#pragma once

#include <Eigen/Core>
#include <cstdio>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

#include "bimanual/control/qp/qp_problem.hpp"
#include "bimanual/control/seiko/seiko.hpp"

namespace bimanual::qp {

// A problem of sizes known only at run time (as read from a file).
struct DynamicProblem {
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  Eigen::MatrixXd A_eq;
  Eigen::VectorXd b_eq;
  Eigen::MatrixXd C;
  Eigen::VectorXd lb, ub;
  int vars() const { return static_cast<int>(g.size()); }
  int eqs() const { return static_cast<int>(b_eq.size()); }
  int ineqs() const { return static_cast<int>(lb.size()); }
};

// Strided views of a problem's data, so that one non-template writer serves every size.
struct MatrixView {
  const double* data = nullptr;
  int rows = 0, cols = 0;
  int row_stride = 0, col_stride = 0;  // entry (r, c) at data[r * row_stride + c * col_stride]
  double operator()(int r, int c) const { return data[r * row_stride + c * col_stride]; }
};

struct ProblemView {
  int n = 0, me = 0, mi = 0;
  MatrixView H, g, A_eq, b_eq, C, lb, ub;  // vectors are rows x 1
};

template <typename Derived>
MatrixView viewOf(const Eigen::PlainObjectBase<Derived>& m) {
  // Eigen stores 1 x N fixed-size matrices row-major, everything else here column-major.
  const int outer = static_cast<int>(m.outerStride());
  const int inner = static_cast<int>(m.innerStride());
  return Derived::IsRowMajor ? MatrixView{m.data(), static_cast<int>(m.rows()),
                                          static_cast<int>(m.cols()), outer, inner}
                             : MatrixView{m.data(), static_cast<int>(m.rows()),
                                          static_cast<int>(m.cols()), inner, outer};
}

template <int N, int ME, int MI>
ProblemView viewOf(const Problem<N, ME, MI>& p) {
  return ProblemView{N,
                     ME,
                     MI,
                     viewOf(p.H),
                     viewOf(p.g),
                     viewOf(p.A_eq),
                     viewOf(p.b_eq),
                     viewOf(p.C),
                     viewOf(p.lb),
                     viewOf(p.ub)};
}
ProblemView viewOf(const DynamicProblem& p);

// Appends one problem. `comment` (may be null) is written first as a `# ...` line. Returns false
// when the FILE* reports a write error.
bool writeProblem(std::FILE* file, const ProblemView& problem, const char* comment = nullptr);
bool writeProblem(std::ostream& out, const ProblemView& problem, const char* comment = nullptr);
template <int N, int ME, int MI>
bool writeProblem(std::FILE* file, const Problem<N, ME, MI>& p, const char* comment = nullptr) {
  return writeProblem(file, viewOf(p), comment);
}
template <int N, int ME, int MI>
bool writeProblem(std::ostream& out, const Problem<N, ME, MI>& p, const char* comment = nullptr) {
  return writeProblem(out, viewOf(p), comment);
}

// The largest problem a file may hold: N*(N+ME+MI) numbers (80 MB of matrices).
inline constexpr long long kMaxQpNumbers = 10'000'000;

// Streaming reader. next() returns true with the next problem and false at the end of the input;
// malformed input throws std::runtime_error "<source>:<line>: <what>".
class QpReader {
 public:
  QpReader(std::istream& in, std::string source_name);
  bool next(DynamicProblem& problem);

 private:
  bool nextDataLine(std::vector<std::string>& tokens);
  [[noreturn]] void fail(const std::string& what) const;
  void readRow(const char* tag, int count, double* out, int stride);

  std::istream& in_;
  std::string source_;
  int line_ = 0;
  std::vector<std::string> tokens_;
  bool pending_ = false;  // tokens_ holds a line read ahead
};

// Reads a whole file. Throws std::runtime_error naming the file (and the line) on failure.
std::vector<DynamicProblem> readQpFile(const std::string& path);

// Copies into a fixed-size problem. Throws std::runtime_error naming both sizes when they differ.
template <int N, int ME, int MI>
void toFixed(const DynamicProblem& d, Problem<N, ME, MI>& p) {
  if (d.vars() != N || d.eqs() != ME || d.ineqs() != MI) {
    throw std::runtime_error("problem has sizes " + std::to_string(d.vars()) + "/" +
                             std::to_string(d.eqs()) + "/" + std::to_string(d.ineqs()) +
                             ", expected " + std::to_string(N) + "/" + std::to_string(ME) + "/" +
                             std::to_string(MI));
  }
  p.H = d.H;
  p.g = d.g;
  p.A_eq = d.A_eq;
  p.b_eq = d.b_eq;
  p.C = d.C;
  p.lb = d.lb;
  p.ub = d.ub;
}

template <int N, int ME, int MI>
DynamicProblem toDynamic(const Problem<N, ME, MI>& p) {
  return DynamicProblem{p.H, p.g, p.A_eq, p.b_eq, p.C, p.lb, p.ub};
}

// Solutions files (bench_qp --solutions, tests/control/qp/cvxopt_oracle.py): one line per problem,
// a status word (toString(Status), or an oracle's own word) then the solution entries as %.17g.
struct SolutionRecord {
  std::string status;
  Eigen::VectorXd x;
};
bool writeSolution(std::FILE* file, const char* status, const double* x, int n);
// Throws std::runtime_error "<path>:<line>: ..." (or "<path>: cannot open").
std::vector<SolutionRecord> readSolutionsFile(const std::string& path);

// Formats like printf("%.17g") but independent of the C locale; returns the length written.
int formatDouble(double value, char* buffer, int size);

// QP recording (a diagnostic option; it does file I/O, so never in a real-time cycle): every
// `stride`-th QP SEIKO builds is appended to `file` in the plain-text QP format (qp_file.hpp,
// docs/qp_file_format.md), up to `max_problems` (-1: no limit).
struct QpFileRecorder {
  std::FILE* file = nullptr;
  int stride = 1;
  int max_problems = -1;
  int seen = 0, written = 0;
  bool ok = true;  // false after a write error
};
// Starts recording `seiko`'s QPs into `recorder` (nullptr stops). The recorder must outlive it.
void recordQps(seiko::Seiko& seiko, QpFileRecorder* recorder);

}  // namespace bimanual::qp
