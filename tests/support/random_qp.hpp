// Random feasible QPs and a KKT checker, shared by the QP tests and bench_qp --generate.
//
// Construction: pick a feasible point x0 first, make every equality pass through it and every
// inequality interval contain C x0, then pull the unconstrained minimum far away from x0 so that
// many rows are active at the optimum.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "bimanual/control/qp/qp_problem.hpp"

namespace bimanual::qp::testing {

struct RandomQpOptions {
  double lower_only = 0.15;  // share of rows with ub = +inf
  double upper_only = 0.15;  // share of rows with lb = -inf
  double unbounded = 0.03;   // share of rows with both bounds infinite (ignored by the solver)
  int equality_rows = 2;     // inequality rows with lb == ub
  double pull = 5.0;         // distance scale of the unconstrained minimum from x0
  double log10_cond = 3.0;   // spread of H's column scaling (log10)
};

template <int N, int ME, int MI>
void randomFeasibleQp(std::mt19937_64& rng, Problem<N, ME, MI>& p,
                      const RandomQpOptions& o = RandomQpOptions()) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const auto randn = [&]() { return normal(rng); };
  const double inf = std::numeric_limits<double>::infinity();

  Eigen::Matrix<double, N, N> M;
  for (int j = 0; j < N; ++j) {
    const double scale = std::pow(10.0, o.log10_cond * (uniform(rng) - 0.5) / 2.0);
    for (int i = 0; i < N; ++i) M(i, j) = scale * randn();
  }
  p.H = M * M.transpose() / N + 1e-2 * Eigen::Matrix<double, N, N>::Identity();
  p.H = 0.5 * (p.H + p.H.transpose()).eval();

  Eigen::Matrix<double, N, 1> x0, x_far;
  for (int i = 0; i < N; ++i) x0(i) = randn();
  for (int i = 0; i < N; ++i) x_far(i) = x0(i) + o.pull * randn();
  p.g = -p.H * x_far;

  for (int r = 0; r < ME; ++r) {
    for (int c = 0; c < N; ++c) p.A_eq(r, c) = randn();
  }
  p.b_eq = p.A_eq * x0;

  for (int r = 0; r < MI; ++r) {
    for (int c = 0; c < N; ++c) p.C(r, c) = randn();
  }
  const Eigen::Matrix<double, MI, 1> v = p.C * x0;
  for (int r = 0; r < MI; ++r) {
    p.lb(r) = v(r) - 2.0 * uniform(rng);
    p.ub(r) = v(r) + 2.0 * uniform(rng);
    if (r < o.equality_rows && ME + o.equality_rows <= N) {
      p.lb(r) = p.ub(r) = v(r);
      continue;
    }
    const double kind = uniform(rng);
    if (kind < o.lower_only) {
      p.ub(r) = inf;
    } else if (kind < o.lower_only + o.upper_only) {
      p.lb(r) = -inf;
    } else if (kind < o.lower_only + o.upper_only + o.unbounded) {
      p.lb(r) = -inf;
      p.ub(r) = inf;
    }
  }
}

struct KktResiduals {
  double stationarity = 0.0;     // |H x + g + A_eq^T y + C^T z|_inf
  double primal = 0.0;           // worst equality residual or bound violation
  double complementarity = 0.0;  // worst |z_i| * distance of row i to the bound z_i points at
  double dual_sign = 0.0;        // worst multiplier on a side without a finite bound
  double worst() const {
    return std::max(std::max(stationarity, primal), std::max(complementarity, dual_sign));
  }
};

template <int N, int ME, int MI>
KktResiduals kktResiduals(const Problem<N, ME, MI>& p, const Eigen::Matrix<double, N, 1>& x,
                          const Eigen::Matrix<double, ME, 1>& y,
                          const Eigen::Matrix<double, MI, 1>& z) {
  KktResiduals k;
  Eigen::Matrix<double, N, 1> grad = p.H * x + p.g;
  if constexpr (ME > 0) grad += p.A_eq.transpose() * y;
  if constexpr (MI > 0) grad += p.C.transpose() * z;
  k.stationarity = grad.template lpNorm<Eigen::Infinity>();
  if constexpr (ME > 0) k.primal = (p.A_eq * x - p.b_eq).template lpNorm<Eigen::Infinity>();
  const Eigen::Matrix<double, MI, 1> cx = p.C * x;
  for (int i = 0; i < MI; ++i) {
    const bool has_lo = std::isfinite(p.lb(i)), has_hi = std::isfinite(p.ub(i));
    if (has_lo) k.primal = std::max(k.primal, p.lb(i) - cx(i));
    if (has_hi) k.primal = std::max(k.primal, cx(i) - p.ub(i));
    if (z(i) < 0.0) {
      if (has_lo) {
        k.complementarity = std::max(k.complementarity, -z(i) * std::abs(cx(i) - p.lb(i)));
      } else {
        k.dual_sign = std::max(k.dual_sign, -z(i));
      }
    } else if (z(i) > 0.0) {
      if (has_hi) {
        k.complementarity = std::max(k.complementarity, z(i) * std::abs(p.ub(i) - cx(i)));
      } else {
        k.dual_sign = std::max(k.dual_sign, z(i));
      }
    }
  }
  return k;
}

}  // namespace bimanual::qp::testing
