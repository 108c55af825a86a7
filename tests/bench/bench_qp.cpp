// bench_qp: replays a QP file (docs/qp_file_format.md) through the fixed-size Goldfarb-Idnani
// solver and prints p50/p99/max solve time and mean iterations, cold and warm started (warm: each
// problem starts from the previous problem's active set, as consecutive control cycles do).
//
//   bench_qp FILE [--solutions OUT] [--repeat K]
//   bench_qp --generate FILE [--count N] [--seed S] [--sequence L]
//
// --solutions OUT writes one line per problem: the cold solve's status word (toString(Status)),
// then its solution entries as %.17g (zeros when not optimal). --generate writes random feasible
// SEIKO-sized (26/12/92) problems made by tests/support/random_qp.hpp, so the bench runs without
// SEIKO; with --sequence L each fresh random problem is followed by L-1 slightly drifted copies (a
// model of consecutive control cycles, where warm starting pays off). A measuring tool, not a test:
// nothing here asserts a time.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "bimanual/control/qp/qp_solver.hpp"
#include "bimanual/host_tools/qp_file/qp_file.hpp"
#include "random_qp.hpp"

namespace {

using namespace bimanual::qp;

struct Stats {
  std::vector<double> micros;
  double iterations = 0.0;
  int solves = 0, optimal = 0, warm_started = 0, fell_back = 0;
  void print(const char* name) {
    std::sort(micros.begin(), micros.end());
    const auto pct = [&](double q) {
      const std::size_t i = static_cast<std::size_t>(q * static_cast<double>(micros.size() - 1));
      return micros[i];
    };
    std::printf("%-5s %10.2f %10.2f %10.2f %10.2f %6d/%d", name, pct(0.5), pct(0.99), micros.back(),
                iterations / solves, optimal, solves);
    if (warm_started + fell_back > 0) {
      std::printf("   warm-started %d, fell back to cold %d", warm_started, fell_back);
    }
    std::printf("\n");
  }
};

struct Options {
  std::string file, solutions;
  int repeat = 5;
};

template <int N, int ME, int MI>
int run(const std::vector<DynamicProblem>& dynamic, const Options& o) {
  std::vector<Problem<N, ME, MI>> problems(dynamic.size());
  for (std::size_t k = 0; k < dynamic.size(); ++k) toFixed(dynamic[k], problems[k]);
  auto cold = std::make_unique<Solver<N, ME, MI>>();
  auto warm = std::make_unique<Solver<N, ME, MI>>();
  Eigen::Matrix<double, N, 1> x, xw;
  std::vector<Eigen::Matrix<double, N, 1>> cold_x(problems.size());
  std::vector<Status> cold_status(problems.size());
  Stats cs, ws;
  double worst_diff = 0.0;
  for (int rep = 0; rep < o.repeat; ++rep) {
    warm->resetWarmStart();
    for (std::size_t k = 0; k < problems.size(); ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      const Status sc = cold->solve(problems[k], x);
      const auto t1 = std::chrono::steady_clock::now();
      const Status sw = warm->solveWarm(problems[k], xw);
      const auto t2 = std::chrono::steady_clock::now();
      cs.micros.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      ws.micros.push_back(std::chrono::duration<double, std::micro>(t2 - t1).count());
      cs.iterations += cold->iterations();
      ws.iterations += warm->iterations();
      ++cs.solves;
      ++ws.solves;
      cs.optimal += sc == Status::kOptimal;
      ws.optimal += sw == Status::kOptimal;
      ws.warm_started += warm->warmStarted();
      ws.fell_back += warm->fellBackToCold();
      if (sc == Status::kOptimal && sw == Status::kOptimal) {
        worst_diff = std::max(worst_diff, (x - xw).template lpNorm<Eigen::Infinity>());
      }
      if (rep == 0) {
        cold_x[k] = x;
        cold_status[k] = sc;
      }
    }
  }
  std::printf("bench_qp %s: %zu problems of size %d/%d/%d, repeat %d\n", o.file.c_str(),
              problems.size(), N, ME, MI, o.repeat);
  std::printf("%-5s %10s %10s %10s %10s %8s\n", "", "p50 [us]", "p99 [us]", "max [us]", "mean iter",
              "optimal");
  cs.print("cold");
  ws.print("warm");
  std::printf("worst |x_cold - x_warm|_inf = %.3g\n", worst_diff);
  if (!o.solutions.empty()) {
    std::FILE* f = std::fopen(o.solutions.c_str(), "w");
    if (f == nullptr) {
      std::fprintf(stderr, "bench_qp: cannot write %s\n", o.solutions.c_str());
      return 1;
    }
    for (std::size_t k = 0; k < problems.size(); ++k) {
      writeSolution(f, toString(cold_status[k]), cold_x[k].data(), N);
    }
    std::fclose(f);
  }
  return 0;
}

// Sizes with a compiled solver instance: SEIKO's (92 rows as specified, 62 as SEIKO records today)
// and the test generator's small sizes.
int dispatch(const std::vector<DynamicProblem>& problems, const Options& o) {
  const int n = problems[0].vars(), me = problems[0].eqs(), mi = problems[0].ineqs();
  for (std::size_t k = 1; k < problems.size(); ++k) {
    if (problems[k].vars() != n || problems[k].eqs() != me || problems[k].ineqs() != mi) {
      std::fprintf(stderr,
                   "bench_qp: %s: problem %zu has sizes %d/%d/%d, problem 0 has %d/%d/%d;"
                   " a file must hold one size\n",
                   o.file.c_str(), k, problems[k].vars(), problems[k].eqs(), problems[k].ineqs(), n,
                   me, mi);
      return 1;
    }
  }
  if (n == 26 && me == 12 && mi == 92) return run<26, 12, 92>(problems, o);
  if (n == 26 && me == 12 && mi == 62) return run<26, 12, 62>(problems, o);
  if (n == 8 && me == 2 && mi == 20) return run<8, 2, 20>(problems, o);
  if (n == 10 && me == 0 && mi == 15) return run<10, 0, 15>(problems, o);
  std::fprintf(stderr,
               "bench_qp: %s: unsupported sizes %d/%d/%d (supported N/ME/MI: 26/12/92, 26/12/62, "
               "8/2/20, 10/0/15; add a line to dispatch() in tests/bench/bench_qp.cpp)\n",
               o.file.c_str(), n, me, mi);
  return 1;
}

// Drifts a problem slightly, as consecutive control cycles do: linear terms, right-hand sides,
// bounds and a few constraint entries move by about `scale`.
void drift(std::mt19937_64& rng, double scale, Problem<26, 12, 92>& p) {
  std::normal_distribution<double> noise(0.0, scale);
  for (int i = 0; i < 26; ++i) p.g(i) += noise(rng) * (1.0 + std::abs(p.g(i)));
  for (int i = 0; i < 12; ++i) p.b_eq(i) += noise(rng);
  for (int i = 0; i < 92; ++i) {
    const double shift = noise(rng);
    p.lb(i) += shift;
    p.ub(i) += shift;
    p.C(i, i % 26) += noise(rng);
  }
}

int generate(const std::string& path, int count, std::uint64_t seed, int sequence,
             double drift_scale) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) {
    std::fprintf(stderr, "bench_qp: cannot write %s\n", path.c_str());
    return 1;
  }
  std::mt19937_64 rng(seed);
  auto p = std::make_unique<Problem<26, 12, 92>>();
  for (int k = 0; k < count; ++k) {
    if (k % sequence == 0) {
      testing::randomFeasibleQp(rng, *p);
    } else {
      drift(rng, drift_scale, *p);  // feasibility of a drifted problem is not guaranteed
    }
    const std::string comment = "random problem " + std::to_string(k) + ", seed " +
                                std::to_string(seed) + ", sequence " + std::to_string(sequence);
    if (!writeProblem(f, *p, comment.c_str())) {
      std::fprintf(stderr, "bench_qp: write error on %s\n", path.c_str());
      std::fclose(f);
      return 1;
    }
  }
  std::fclose(f);
  return 0;
}

int usage() {
  std::fprintf(stderr,
               "usage: bench_qp FILE [--solutions OUT] [--repeat K]\n"
               "       bench_qp --generate FILE [--count N] [--seed S] [--sequence L]\n");
  return 2;
}

bool parseInt(const char* s, long long& v) {
  char* end = nullptr;
  v = std::strtoll(s, &end, 10);
  return end != s && *end == '\0';
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  std::string generate_path;
  long long count = 1000, seed = 1, sequence = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    long long v = 0;
    if (a == "--generate" && has_value) {
      generate_path = argv[++i];
    } else if (a == "--solutions" && has_value) {
      o.solutions = argv[++i];
    } else if ((a == "--repeat" || a == "--count" || a == "--seed" || a == "--sequence") &&
               has_value) {
      if (!parseInt(argv[++i], v) || v < (a == "--seed" ? 0 : 1)) {
        std::fprintf(stderr, "bench_qp: %s needs a positive integer, got '%s'\n", a.c_str(),
                     argv[i]);
        return 2;
      }
      if (a == "--repeat") o.repeat = static_cast<int>(v);
      if (a == "--count") count = v;
      if (a == "--seed") seed = v;
      if (a == "--sequence") sequence = v;
    } else if (!a.empty() && a[0] != '-' && o.file.empty()) {
      o.file = a;
    } else {
      std::fprintf(stderr, "bench_qp: unexpected argument '%s'\n", a.c_str());
      return usage();
    }
  }
  if (!generate_path.empty()) {
    return generate(generate_path, static_cast<int>(count), static_cast<std::uint64_t>(seed),
                    static_cast<int>(sequence), 1e-3);
  }
  if (o.file.empty()) return usage();
  std::vector<DynamicProblem> problems;
  try {
    problems = readQpFile(o.file);
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "bench_qp: %s\n", e.what());
    return 1;
  }
  if (problems.empty()) {
    std::fprintf(stderr, "bench_qp: %s: no problems in file\n", o.file.c_str());
    return 1;
  }
  return dispatch(problems, o);
}
