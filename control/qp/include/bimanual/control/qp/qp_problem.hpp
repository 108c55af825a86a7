// A dense, strictly convex quadratic program with compile-time sizes:
//
//   minimise    1/2 x^T H x + g^T x
//   subject to  A_eq x = b_eq                 (ME rows)
//               lb <= C x <= ub                (MI double-sided rows; +-infinity allowed)
//
// H must be symmetric positive definite. Sizes are template parameters so that the solver's
// workspace is fixed at compile time (SEIKO: N = 26, ME = 12, MI = 62 double-sided rows, the
// paper's 92 one-sided ones; seiko.hpp's kVars, kEqRows, kIneqRows).
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace bimanual::qp {

template <int N, int ME, int MI>
struct Problem {
  static constexpr int kVars = N, kEq = ME, kIneq = MI;
  Eigen::Matrix<double, N, N> H;
  Eigen::Matrix<double, N, 1> g;
  Eigen::Matrix<double, ME, N> A_eq;
  Eigen::Matrix<double, ME, 1> b_eq;
  Eigen::Matrix<double, MI, N> C;
  Eigen::Matrix<double, MI, 1> lb, ub;
};

// What a solve returns (the real-time status shape of docs/architecture.md, "Errors": a code,
// ok(), and toString() in words). Only kOptimal carries a solution.
// clang-format off: clang-format 14 breaks an enum that carries an attribute
enum class [[nodiscard]] Status : std::uint8_t{
    kOptimal = 0,
    kInfeasible,      // constraints cannot be satisfied (dual unbounded / inconsistent equalities)
    kIterationLimit,  // cap reached; the dual method's iterates are not primal feasible, so the
                      // solver (qp_solver.hpp) returns x = 0, as on every non-optimal status
    kNumericalFailure,  // H not positive definite, NaN/Inf in the data, or breakdown
};
// clang-format on

constexpr bool ok(Status status) noexcept { return status == Status::kOptimal; }
// "optimal", "infeasible", ... Static strings only.
const char* toString(Status status) noexcept;

}  // namespace bimanual::qp
