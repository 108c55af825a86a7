// QP file format: writer (usable from SEIKO's recording option) and reader (tools and tests).
#include "bimanual/host_tools/qp_file/qp_file.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace bimanual::qp {

int formatDouble(double value, char* buffer, int size) {
  if (std::isnan(value)) return std::snprintf(buffer, static_cast<std::size_t>(size), "nan");
  const auto result = std::to_chars(buffer, buffer + size, value, std::chars_format::general, 17);
  if (result.ec != std::errc()) return 0;
  return static_cast<int>(result.ptr - buffer);
}

ProblemView viewOf(const DynamicProblem& p) {
  return ProblemView{p.vars(),       p.eqs(),        p.ineqs(),   viewOf(p.H),  viewOf(p.g),
                     viewOf(p.A_eq), viewOf(p.b_eq), viewOf(p.C), viewOf(p.lb), viewOf(p.ub)};
}

namespace {

// Writes a problem through `put(const char*, int)`; one line is formatted at a time into a stack
// buffer flushed whenever it fills, so the writer itself never allocates.
template <typename Put>
void emitProblem(const ProblemView& p, const char* comment, Put&& put) {
  char buffer[512];
  int used = 0;
  const auto flush = [&]() {
    if (used > 0) put(buffer, used);
    used = 0;
  };
  const auto text = [&](const char* s) {
    const int len = static_cast<int>(std::strlen(s));
    if (used + len >= static_cast<int>(sizeof(buffer))) flush();
    if (len >= static_cast<int>(sizeof(buffer))) {
      put(s, len);
      return;
    }
    std::memcpy(buffer + used, s, static_cast<std::size_t>(len));
    used += len;
  };
  const auto number = [&](double v) {
    if (used + 40 >= static_cast<int>(sizeof(buffer))) flush();
    buffer[used++] = ' ';
    used += formatDouble(v, buffer + used, 32);
  };
  if (comment != nullptr) {
    text("# ");
    text(comment);
    text("\n");
  }
  char header[64];
  std::snprintf(header, sizeof(header), "qp %d %d %d\n", p.n, p.me, p.mi);
  text(header);
  const auto matrixRows = [&](const char* tag, const MatrixView& m) {
    for (int r = 0; r < m.rows; ++r) {
      text(tag);
      for (int c = 0; c < m.cols; ++c) number(m(r, c));
      text("\n");
    }
  };
  const auto vectorRow = [&](const char* tag, const MatrixView& v) {
    text(tag);
    for (int r = 0; r < v.rows; ++r) number(v(r, 0));
    text("\n");
  };
  matrixRows("H", p.H);
  vectorRow("g", p.g);
  matrixRows("A_eq", p.A_eq);
  vectorRow("b_eq", p.b_eq);
  matrixRows("C", p.C);
  vectorRow("lb", p.lb);
  vectorRow("ub", p.ub);
  flush();
}

bool parseDouble(const std::string& token, double& value) {
  const char* first = token.data();
  const char* last = first + token.size();
  if (first != last && *first == '+') ++first;  // from_chars rejects a leading '+'
  const auto result = std::from_chars(first, last, value);
  return result.ec == std::errc() && result.ptr == last;
}

bool parseInt(const std::string& token, int& value) {
  const auto result = std::from_chars(token.data(), token.data() + token.size(), value);
  return result.ec == std::errc() && result.ptr == token.data() + token.size();
}

void splitTokens(const std::string& line, std::vector<std::string>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    std::size_t j = i;
    while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
    if (j > i) tokens.emplace_back(line, i, j - i);
    i = j;
  }
}

}  // namespace

bool writeProblem(std::FILE* file, const ProblemView& problem, const char* comment) {
  bool ok = true;
  emitProblem(problem, comment, [&](const char* s, int n) {
    ok = ok && std::fwrite(s, 1, static_cast<std::size_t>(n), file) == static_cast<std::size_t>(n);
  });
  return ok && std::ferror(file) == 0;
}

bool writeProblem(std::ostream& out, const ProblemView& problem, const char* comment) {
  emitProblem(problem, comment, [&](const char* s, int n) { out.write(s, n); });
  return static_cast<bool>(out);
}

QpReader::QpReader(std::istream& in, std::string source_name)
    : in_(in), source_(std::move(source_name)) {}

void QpReader::fail(const std::string& what) const {
  throw std::runtime_error(source_ + ":" + std::to_string(line_) + ": " + what);
}

// Next line that is neither blank nor a comment, split into tokens; false at end of input.
bool QpReader::nextDataLine(std::vector<std::string>& tokens) {
  if (pending_) {
    pending_ = false;
    return true;
  }
  std::string line;
  while (std::getline(in_, line)) {
    ++line_;
    splitTokens(line, tokens);
    if (!tokens.empty() && tokens[0][0] != '#') return true;
  }
  tokens.clear();
  return false;
}

void QpReader::readRow(const char* tag, int count, double* out, int stride) {
  if (!nextDataLine(tokens_)) {
    ++line_;
    fail(std::string("unexpected end of file, expected a '") + tag + "' row");
  }
  if (tokens_[0] != tag) {
    fail(std::string("expected a '") + tag + "' row, found '" + tokens_[0] + "'");
  }
  const int found = static_cast<int>(tokens_.size()) - 1;
  if (found != count) {
    fail(std::string("'") + tag + "' row needs " + std::to_string(count) + " numbers, found " +
         std::to_string(found));
  }
  for (int k = 0; k < count; ++k) {
    if (!parseDouble(tokens_[k + 1], out[k * stride])) {
      fail(std::string("'") + tag + "' entry " + std::to_string(k + 1) + " is not a number: '" +
           tokens_[k + 1] + "'");
    }
  }
}

bool QpReader::next(DynamicProblem& p) {
  if (!nextDataLine(tokens_)) return false;
  int n = 0, me = 0, mi = 0;
  if (tokens_[0] != "qp") fail("expected a header 'qp N ME MI', found '" + tokens_[0] + "'");
  if (tokens_.size() != 4 || !parseInt(tokens_[1], n) || !parseInt(tokens_[2], me) ||
      !parseInt(tokens_[3], mi)) {
    fail("header must be 'qp N ME MI' with three integers");
  }
  if (n <= 0 || me < 0 || mi < 0)
    fail("sizes out of range in header (need N > 0, ME >= 0, MI >= 0)");
  // The matrices are allocated before their rows are read: a header must not ask for more memory
  // than any QP this format carries needs (found by fuzz_qp_file: "qp 65000 0 0", 34 GB).
  const long long numbers = static_cast<long long>(n) * (static_cast<long long>(n) + me + mi);
  if (numbers > kMaxQpNumbers) {
    fail("header 'qp " + std::to_string(n) + " " + std::to_string(me) + " " + std::to_string(mi) +
         "' needs N*(N+ME+MI) = " + std::to_string(numbers) + " numbers, at most " +
         std::to_string(kMaxQpNumbers) + " (80 MB)");
  }
  p.H.resize(n, n);
  p.g.resize(n);
  p.A_eq.resize(me, n);
  p.b_eq.resize(me);
  p.C.resize(mi, n);
  p.lb.resize(mi);
  p.ub.resize(mi);
  // Matrices are column-major: row r starts at data() + r with stride rows().
  for (int r = 0; r < n; ++r) {
    readRow("H", n, p.H.data() + r, n);
  }
  readRow("g", n, p.g.data(), 1);
  for (int r = 0; r < me; ++r) {
    readRow("A_eq", n, p.A_eq.data() + r, me);
  }
  readRow("b_eq", me, p.b_eq.data(), 1);
  for (int r = 0; r < mi; ++r) {
    readRow("C", n, p.C.data() + r, mi);
  }
  readRow("lb", mi, p.lb.data(), 1);
  readRow("ub", mi, p.ub.data(), 1);
  return true;
}

std::vector<DynamicProblem> readQpFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  QpReader reader(in, path);
  std::vector<DynamicProblem> problems;
  DynamicProblem p;
  while (reader.next(p)) problems.push_back(p);
  return problems;
}

bool writeSolution(std::FILE* file, const char* status, const double* x, int n) {
  std::fputs(status, file);
  char buffer[40];
  for (int i = 0; i < n; ++i) {
    buffer[0] = ' ';
    const int len = formatDouble(x[i], buffer + 1, 38);
    std::fwrite(buffer, 1, static_cast<std::size_t>(len + 1), file);
  }
  std::fputc('\n', file);
  return std::ferror(file) == 0;
}

std::vector<SolutionRecord> readSolutionsFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::vector<SolutionRecord> records;
  std::string line;
  std::vector<std::string> tokens;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    splitTokens(line, tokens);
    if (tokens.empty() || tokens[0][0] == '#') continue;
    SolutionRecord rec;
    rec.status = tokens[0];
    rec.x.resize(static_cast<Eigen::Index>(tokens.size()) - 1);
    for (std::size_t k = 1; k < tokens.size(); ++k) {
      if (!parseDouble(tokens[k], rec.x(static_cast<Eigen::Index>(k) - 1))) {
        throw std::runtime_error(path + ":" + std::to_string(line_no) + ": entry " +
                                 std::to_string(k) + " is not a number: '" + tokens[k] + "'");
      }
    }
    records.push_back(std::move(rec));
  }
  return records;
}

namespace {
void recordQp(void* user, const seiko::SeikoQp& problem) {
  auto* r = static_cast<QpFileRecorder*>(user);
  const int index = r->seen++;
  if (r->file == nullptr || !r->ok || index % r->stride != 0) return;
  if (r->max_problems >= 0 && r->written >= r->max_problems) return;
  char comment[64];
  std::snprintf(comment, sizeof(comment), "seiko qp %d", index);
  r->ok = writeProblem(r->file, problem, comment);
  if (r->ok) ++r->written;
}
}  // namespace

void recordQps(seiko::Seiko& seiko, QpFileRecorder* recorder) {
  if (recorder != nullptr && recorder->stride < 1) recorder->stride = 1;
  seiko.setQpObserver(recorder != nullptr ? &recordQp : nullptr, recorder);
}

}  // namespace bimanual::qp
