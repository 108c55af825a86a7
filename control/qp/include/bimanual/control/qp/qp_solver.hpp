// Dense, strictly convex QP solver: the dual active-set method of Goldfarb and Idnani (1983),
// "A numerically stable dual method for solving strictly convex quadratic programs".
//
// Single purpose and allocation-free: every buffer is a fixed-size member, sized by the template
// parameters, so solve() never touches the heap, never throws and does no I/O.
//
// Method. H = L L^T (Cholesky, once per solve). The iterate is the minimiser of the QP restricted
// to an active set A of constraints held as equalities, which is "dual feasible" (inequality
// multipliers >= 0). The factorisation J = L^{-T} Q, J^T N_A = [R; 0] is updated by Givens
// rotations when a constraint enters or leaves A, so each step costs O(N^2) plus one C*x product
// per added constraint. Equalities (A_eq rows and lb == ub rows) enter first and never leave; they
// and the warm-start hint's rows enter as one block (Householder QR of L^{-1} N_A, one J = L^{-T} Q
// product) rather than one Givens pass over J each.
//
// Multiplier convention (for KKT checks): at the solution
//   H x + g + A_eq^T y + C^T z = 0,
// with z_i < 0 only where row i sits on its lower bound, z_i > 0 only where it sits on its upper
// bound, z_i of any sign on lb == ub rows, and z_i = 0 on inactive rows.
//
// Failure: on every status other than kOptimal, x is set to ZERO (never NaN; for SEIKO a zero step
// holds the state), the multipliers are zero and the stored warm-start active set is left as it was
// after the last optimal solve.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "bimanual/control/qp/qp_problem.hpp"

namespace bimanual::qp {

// Which bound of an inequality row is held active.
enum class Bound : std::int8_t { kLower = 1, kUpper = -1, kEquality = 2 };

struct ActiveRow {
  int row = 0;  // index into C / lb / ub
  Bound side = Bound::kLower;
};

// Inequality rows active at a solution; used as a warm-start hint.
template <int N>
struct ActiveSet {
  std::array<ActiveRow, N> rows{};
  int size = 0;
  void clear() { size = 0; }
};

template <int N, int ME, int MI>
class Solver {
  static_assert(N > 0 && ME >= 0 && MI >= 0, "QP sizes must be compile-time and non-negative");
  static_assert(ME <= N, "more equalities than variables cannot be linearly independent");

 public:
  using Vector = Eigen::Matrix<double, N, 1>;
  using Matrix = Eigen::Matrix<double, N, N>;
  using ProblemType = Problem<N, ME, MI>;

  struct Settings {
    // Cap on Goldfarb-Idnani steps (each step adds or drops one constraint).
    int max_iterations = 200;
    // A row is violated when its violation divided by the row's 2-norm exceeds this.
    double tolerance = 1e-10;
    // A constraint is linearly dependent on the active set when the part of its normal outside the
    // active span (in the H^{-1} metric) is below this fraction of the whole.
    double dependence_tolerance = 1e-12;
    // A dependent equality is redundant (skipped) when its residual is below this times max(1,|b|).
    double equality_tolerance = 1e-9;
    // Cholesky pivots below this times the diagonal entry of H mean H is not positive definite.
    double pivot_tolerance = 1e-14;
    // solveWarm() re-solves cold when the warm-started solve is not optimal.
    bool fall_back_to_cold = true;
  };

  Solver() = default;
  explicit Solver(const Settings& settings) : settings_(settings) {}

  const Settings& settings() const { return settings_; }
  void setSettings(const Settings& settings) { settings_ = settings; }

  // Cold start from the unconstrained minimum.
  Status solve(const ProblemType& p, Vector& x) {
    fell_back_ = false;
    warm_used_ = false;
    return finish(run(p, nullptr), x);
  }

  // Warm start from the active set of the last optimal solve (cold when there is none). Falls back
  // to a cold solve when the warm-started one is not optimal (Settings::fall_back_to_cold).
  Status solveWarm(const ProblemType& p, Vector& x) {
    hint_ = active_;
    return solveWarm(p, x, hint_);
  }

  // Warm start from a given set of inequality rows (e.g. recorded from another solver instance).
  Status solveWarm(const ProblemType& p, Vector& x, const ActiveSet<N>& hint) {
    fell_back_ = false;
    warm_used_ = hint.size > 0;
    if (!warm_used_) return finish(run(p, nullptr), x);
    Status status = run(p, &hint);
    if (status != Status::kOptimal && settings_.fall_back_to_cold) {
      const int warm_iterations = iterations_;
      const int warm_updates = warm_updates_;
      fell_back_ = true;
      status = run(p, nullptr);
      iterations_ += warm_iterations;
      warm_updates_ += warm_updates;
    }
    return finish(status, x);
  }

  Status status() const { return status_; }
  // Goldfarb-Idnani steps of the last solve (a warm attempt plus its cold fallback both count).
  int iterations() const { return iterations_; }
  // Factorisation updates made to install the warm-start hint (not counted in iterations()).
  int warmUpdates() const { return warm_updates_; }
  // True when the last solve used a warm-start hint and did not fall back to cold.
  bool warmStarted() const { return warm_used_ && !fell_back_; }
  bool fellBackToCold() const { return fell_back_; }
  // Constraints active at the last solution: equalities (incl. lb == ub rows) plus inequalities.
  int numActive() const { return status_ == Status::kOptimal ? q_ : 0; }
  int numActiveInequalities() const { return active_.size; }
  // Inequality rows active at the last optimal solution (lb == ub rows appear as kEquality).
  const ActiveSet<N>& activeSet() const { return active_; }
  const Eigen::Matrix<double, ME, 1>& eqMultipliers() const { return y_; }
  const Eigen::Matrix<double, MI, 1>& ineqMultipliers() const { return z_; }
  // Forgets the warm-start active set.
  void resetWarmStart() { active_.clear(); }

 private:
  // Row classification, computed per solve from lb / ub.
  enum class RowKind : std::uint8_t { kIgnored, kLowerOnly, kUpperOnly, kBoth, kEquality };
  static constexpr int kNoRow = -1;
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  // ---- per-solve preparation -------------------------------------------------------------------
  Status prepare(const ProblemType& p) {
    if (!allFinite(p.H) || !allFinite(p.g) || !allFinite(p.A_eq) || !allFinite(p.b_eq) ||
        !allFinite(p.C)) {
      return Status::kNumericalFailure;
    }
    // All row norms in one pass down C's contiguous columns (a row of C is strided).
    if constexpr (MI > 0) row_norm2_.noalias() = p.C.cwiseAbs2().rowwise().sum();
    for (int i = 0; i < MI; ++i) {
      const Status s = classifyRow(p, i);
      if (s != Status::kOptimal) return s;
    }
    return factorise(p.H);
  }

  // x * 0 is 0 for finite x and NaN for +-inf and NaN: one vectorised sum instead of Eigen's
  // element-wise allFinite().
  template <typename Derived>
  static bool allFinite(const Eigen::MatrixBase<Derived>& m) {
    if constexpr (Derived::SizeAtCompileTime == 0) {
      return true;
    } else {
      return (m.array() * 0.0).sum() == 0.0;
    }
  }

  Status classifyRow(const ProblemType& p, int i) {
    const double lo = p.lb(i), hi = p.ub(i);
    row_side_[i] = 0;
    if (std::isnan(lo) || std::isnan(hi)) return Status::kNumericalFailure;
    if (lo > hi || lo == kInf || hi == -kInf) return Status::kInfeasible;
    const double norm = std::sqrt(row_norm2_(i));
    const bool has_lo = lo > -kInf, has_hi = hi < kInf;
    row_inv_norm_(i) = norm > 0.0 ? 1.0 / norm : 0.0;
    if (norm == 0.0) {
      // 0 = C_i x must lie in [lo, hi]; nothing to enforce otherwise.
      if (lo > settings_.tolerance || hi < -settings_.tolerance) return Status::kInfeasible;
      row_kind_[i] = RowKind::kIgnored;
    } else if (has_lo && has_hi) {
      row_kind_[i] = lo == hi ? RowKind::kEquality : RowKind::kBoth;
    } else if (has_lo) {
      row_kind_[i] = RowKind::kLowerOnly;
    } else {
      row_kind_[i] = has_hi ? RowKind::kUpperOnly : RowKind::kIgnored;
    }
    return Status::kOptimal;
  }

  // H = L L^T, then J0 = L^{-T} (so that J0 J0^T = H^{-1}). Reads the upper triangle of H.
  // Column-oriented throughout (L is column-major): one matrix-vector product per column of L and
  // independent axpys down contiguous columns for J0, all vectorised.
  Status factorise(const Matrix& H) {
    for (int j = 0; j < N; ++j) {
      auto col = L_.col(j).tail(N - j);
      col = H.row(j).tail(N - j).transpose();
      if (j > 0) col.noalias() -= L_.block(j, 0, N - j, j) * L_.row(j).head(j).transpose();
      const double pivot = col(0);
      if (!(pivot > settings_.pivot_tolerance * std::abs(H(j, j)))) {
        return Status::kNumericalFailure;
      }
      const double ljj = std::sqrt(pivot);
      l_inv_diag_(j) = 1.0 / ljj;
      col(0) = ljj;
      col.tail(N - 1 - j) *= l_inv_diag_(j);
    }
    // J0 = L^{-T}, as Z L^T = I by the substitution of substituteEqualities (column l of Z has
    // nonzeros in rows 0..l only). Exact zeros of L (SEIKO's H is block structured) are skipped.
    J_.setIdentity();
    for (int l = 0; l < N; ++l) {
      J_.col(l).head(l + 1) *= l_inv_diag_(l);
      for (int j = l + 1; j < N; ++j) {
        const double ljl = L_(j, l);
        if (ljl != 0.0) J_.col(j).head(l + 1) -= ljl * J_.col(l).head(l + 1);
      }
    }
    return Status::kOptimal;
  }

  // eq_cols_ = L^{-1} A_eq^T, as Z = A_eq L^{-T} by column-oriented substitution on Z (ME x N,
  // column-major: every update is an axpy down a contiguous column of length ME), then transposed.
  void substituteEqualities(const ProblemType& p) {
    if constexpr (ME > 0) {
      eq_rows_ = p.A_eq;
      for (int l = 0; l < N; ++l) {
        eq_rows_.col(l) *= l_inv_diag_(l);
        for (int j = l + 1; j < N; ++j) {
          const double ljl = L_(j, l);
          if (ljl != 0.0) eq_rows_.col(j) -= ljl * eq_rows_.col(l);
        }
      }
      eq_cols_ = eq_rows_.transpose();
    }
  }

  // ---- constraint access -----------------------------------------------------------------------
  // Constraint ids: 0..ME-1 are A_eq rows; ME + i is inequality row i. sign: +1 means n = row,
  // b = lower (or equality value); -1 means n = -row, b = -upper.
  void loadNormal(const ProblemType& p, int id, int sign) {
    d_current_ = false;
    if constexpr (ME > 0) {
      if (id < ME) {
        n_ = p.A_eq.row(id).transpose();
        return;
      }
    }
    if constexpr (MI > 0) {
      n_ = p.C.row(id - ME).transpose();
      if (sign < 0) n_ = -n_;
    }
  }
  static double rhs(const ProblemType& p, int id, int sign) {
    if (id < ME) return p.b_eq(id);
    return sign > 0 ? p.lb(id - ME) : -p.ub(id - ME);
  }

  // ---- Goldfarb-Idnani building blocks ---------------------------------------------------------
  // d = J^T n; z = J2 d2 (primal direction); r = R^{-1} d1 (dual direction). Returns true when n is
  // linearly dependent on the active normals (no primal direction).
  bool computeStep() {
    if (!d_current_) d_.noalias() = J_.transpose() * n_;
    d_current_ = true;
    double d2 = 0.0;
    for (int j = q_; j < N; ++j) d2 += d_(j) * d_(j);
    d2_norm2_ = d2;
    const double tol = settings_.dependence_tolerance;
    const bool dependent = d2 <= tol * tol * d_.squaredNorm();
    z_dir_.setZero();
    if (!dependent) {
      for (int j = q_; j < N; ++j) z_dir_ += d_(j) * J_.col(j);
    }
    r_.head(q_) = d_.head(q_);
    backSubstitute(r_);
    return dependent;
  }

  // Appends the constraint whose d = J^T n is in d_ to the factorisation.
  void addToFactorisation(int id, int sign, double b, double u) {
    for (int j = N - 1; j > q_; --j) {
      double c, s;
      if (!givens(d_(j - 1), d_(j), c, s)) continue;
      d_(j - 1) = c * d_(j - 1) + s * d_(j);
      d_(j) = 0.0;
      rotateJ(j - 1, j, c, s);
    }
    for (int i = 0; i <= q_; ++i) R_(i, q_) = d_(i);
    r_inv_diag_(q_) = 1.0 / d_(q_);
    active_id_[q_] = id;
    active_sign_[q_] = static_cast<std::int8_t>(sign);
    active_b_[q_] = b;
    u_(q_) = u;
    if (id >= ME) row_side_[id - ME] = static_cast<std::int8_t>(sign);
    ++q_;
  }

  // Removes active position k, restoring R to triangular form with Givens rotations.
  void dropFromFactorisation(int k) {
    const int id = active_id_[k];
    if (id >= ME) row_side_[id - ME] = 0;
    for (int col = k; col < q_ - 1; ++col) {
      for (int i = 0; i <= col + 1; ++i) R_(i, col) = R_(i, col + 1);
      active_id_[col] = active_id_[col + 1];
      active_sign_[col] = active_sign_[col + 1];
      active_b_[col] = active_b_[col + 1];
      u_(col) = u_(col + 1);
    }
    for (int i = 0; i < N; ++i) R_(i, q_ - 1) = 0.0;
    for (int j = k; j < q_ - 1; ++j) {
      double c, s;
      if (!givens(R_(j, j), R_(j + 1, j), c, s)) continue;
      for (int col = j; col < q_ - 1; ++col) {
        const double a = R_(j, col), b = R_(j + 1, col);
        R_(j, col) = c * a + s * b;
        R_(j + 1, col) = -s * a + c * b;
      }
      R_(j + 1, j) = 0.0;
      rotateJ(j, j + 1, c, s);
      // Keeps d = J^T n current for the constraint being added (saves a product per drop).
      const double a = d_(j), b = d_(j + 1);
      d_(j) = c * a + s * b;
      d_(j + 1) = c * b - s * a;
    }
    --q_;
    for (int j = k; j < q_; ++j) r_inv_diag_(j) = 1.0 / R_(j, j);
  }

  // v(0:q) <- R^{-1} v(0:q), column-oriented (R is column-major).
  void backSubstitute(Vector& v) const {
    for (int k = q_ - 1; k >= 0; --k) {
      const double vk = v(k) * r_inv_diag_(k);  // no division on the dependency chain
      v(k) = vk;
      v.head(k) -= vk * R_.col(k).head(k);
    }
  }

  static bool givens(double a, double b, double& c, double& s) {
    if (b == 0.0) return false;
    // Entries are bounded by the problem data, so the plain formula cannot overflow.
    const double h = std::sqrt(a * a + b * b);
    c = a / h;
    s = b / h;
    return true;
  }

  void rotateJ(int i, int j, double c, double s) {
    tmp_ = J_.col(i);
    J_.col(i) = c * tmp_ + s * J_.col(j);
    J_.col(j) = c * J_.col(j) - s * tmp_;
  }

  // ---- phases ----------------------------------------------------------------------------------
  // The starting active set (every equality, then the warm-start hint's rows) enters in one block:
  // with J0 = L^{-T}, the columns J0^T n_k = L^{-1} n_k are triangularised by Householder
  // reflectors (A_eq's right-looking, the rest left-looking: each column gets the earlier
  // reflectors, then yields its own), so J0^T N_A = Q [R; 0], and J = J0 Q is formed once at the
  // end, instead of one pass of N - q Givens rotations over J per constraint. x and u then follow
  // from the equality-constrained minimiser. The order and the dependence test are those of adding
  // the rows one by one, so the active set is the same. Equalities never leave.
  Status installStartingSet(const ProblemType& p, const ActiveSet<N>* hint) {
    num_dependent_ = 0;
    if constexpr (ME > 0) {
      // Right-looking: each new reflector goes to the remaining equality columns at once.
      substituteEqualities(p);
      for (int id = 0; id < ME; ++id) {
        if (++iterations_ > settings_.max_iterations) return Status::kIterationLimit;
        d_ = eq_cols_.col(id);
        if (!addReflected(id, 1, p.b_eq(id), q_)) {
          dependent_[num_dependent_++] = id;
          continue;
        }
        const int k = q_ - 1, rest = ME - 1 - id;
        if (rest == 0 || tau_(k) == 0.0) continue;
        auto v = V_.col(k).tail(N - k);
        auto M = eq_cols_.block(k, id + 1, N - k, rest);
        eq_w_.head(rest).noalias() = M.transpose() * v;
        eq_w_.head(rest) *= tau_(k);
        M.noalias() -= v * eq_w_.head(rest).transpose();
      }
    }
    for (int i = 0; i < MI; ++i) {
      if (row_kind_[i] != RowKind::kEquality) continue;
      if (++iterations_ > settings_.max_iterations) return Status::kIterationLimit;
      loadNormal(p, ME + i, 1);
      d_.noalias() = J_.transpose() * n_;
      if (!addReflected(ME + i, 1, p.lb(i))) dependent_[num_dependent_++] = ME + i;
    }
    if (hint != nullptr) addHintRows(p, *hint);
    formJ();
    solveEqualityConstrained(p);
    // A dependent equality is a combination of earlier equalities only (they enter first), so its
    // residual at any point satisfying those is the same: consistent or infeasible.
    for (int k = 0; k < num_dependent_; ++k) {
      const int id = dependent_[k];
      loadNormal(p, id, 1);
      const double b = rhs(p, id, 1);
      if (std::abs(n_.dot(x_) - b) > settings_.equality_tolerance * std::max(1.0, std::abs(b))) {
        return Status::kInfeasible;
      }
    }
    if (hint != nullptr) dropNegativeHintRows(p);
    return Status::kOptimal;
  }

  void addHintRows(const ProblemType& p, const ActiveSet<N>& hint) {
    for (int k = 0; k < hint.size && q_ < N; ++k) {
      const int i = hint.rows[k].row;
      if (i < 0 || i >= MI || row_side_[i] != 0) continue;
      const RowKind kind = row_kind_[i];
      const Bound side = hint.rows[k].side;
      if (kind == RowKind::kIgnored || kind == RowKind::kEquality) continue;
      if (side == Bound::kLower && kind == RowKind::kUpperOnly) continue;
      if (side == Bound::kUpper && kind == RowKind::kLowerOnly) continue;
      if (side == Bound::kEquality) continue;
      const int sign = side == Bound::kLower ? 1 : -1;
      loadNormal(p, ME + i, sign);
      d_.noalias() = J_.transpose() * n_;
      if (addReflected(ME + i, sign, rhs(p, ME + i, sign))) ++warm_updates_;
    }
  }

  // d_ = J0^T n = L^{-1} n of a new constraint. Applies the reflectors from position `applied` on
  // (those before it already are), then appends the constraint at position q_ with its own
  // reflector; false (nothing changed) when n depends on the active normals.
  bool addReflected(int id, int sign, double b, int applied = 0) {
    const int k = q_;
    for (int j = applied; j < k; ++j) {
      if (tau_(j) == 0.0) continue;
      auto v = V_.col(j).tail(N - j);
      auto dj = d_.tail(N - j);
      dj -= (tau_(j) * v.dot(dj)) * v;
    }
    const double tol = settings_.dependence_tolerance;
    const double rest2 = d_.tail(N - k).squaredNorm();
    if (rest2 <= tol * tol * d_.squaredNorm()) return false;
    // Reflector mapping d(k:N) to beta e_k; beta takes the sign opposite to alpha (no
    // cancellation).
    const double alpha = d_(k);
    const double below2 = k + 1 < N ? d_.tail(N - k - 1).squaredNorm() : 0.0;
    double beta = alpha;
    tau_(k) = 0.0;
    V_.col(k).tail(N - k).setZero();  // identity: formJ's blocks read the column all the same
    if (below2 > 0.0) {
      const double norm = std::sqrt(alpha * alpha + below2);
      beta = alpha >= 0.0 ? -norm : norm;
      V_(k, k) = 1.0;
      V_.col(k).tail(N - k - 1) = d_.tail(N - k - 1) * (1.0 / (alpha - beta));
      tau_(k) = (beta - alpha) / beta;
    }
    R_.col(k).head(k) = d_.head(k);
    R_(k, k) = beta;
    active_id_[k] = id;
    active_sign_[k] = static_cast<std::int8_t>(sign);
    active_b_[k] = b;
    u_(k) = 0.0;
    if (id >= ME) row_side_[id - ME] = static_cast<std::int8_t>(sign);
    ++q_;
    return true;
  }

  // J = J0 H_0 H_1 ... H_{q-1}, kBlock reflectors at a time in the compact WY form
  // H_k0 ... H_k0+3 = I - V T V^T (T upper triangular): one pass over J for W = J V and one for
  // J -= (W T) V^T, register-blocked over 4 rows of J, instead of two passes per reflector. Then
  // signs so that R has a positive diagonal, as the Givens updates give it.
  void formJ() {
    if constexpr (N < kBlockedMinN) {
      formJPerReflector();
    } else {
      formJBlocked();
    }
    for (int k = 0; k < q_; ++k) {
      if (R_(k, k) < 0.0) {
        R_.row(k).segment(k, q_ - k) *= -1.0;
        J_.col(k) *= -1.0;
      }
      r_inv_diag_(k) = 1.0 / R_(k, k);
    }
  }

  // Small problems: one matrix-vector product and one rank-1 update of J per reflector. (The
  // blocked form is also wrong on N = 2 with GCC 12 -O2 -DNDEBUG, apparently a miscompile: clang,
  // valgrind and UBSan builds are right; tests/control/qp covers N = 2.)
  void formJPerReflector() {
    for (int k = 0; k < q_; ++k) {
      if (tau_(k) == 0.0) continue;
      auto v = V_.col(k).tail(N - k);
      auto Jk = J_.rightCols(N - k);
      tmp_.noalias() = Jk * v;
      tmp_ *= tau_(k);
      Jk.noalias() -= tmp_ * v.transpose();
    }
  }

  void formJBlocked() {
    for (int k0 = 0; k0 < q_; k0 += kBlock) {
      const int nb = std::min(kBlock, q_ - k0);
      // A short last block uses zero reflectors (V columns zero, T zero) for the rest.
      for (int i = nb; i < kBlock; ++i) V_.col(k0 + i).setZero();
      compactWyT(k0, nb);
      int r = 0;
      for (; r + 4 <= N; r += 4) applyWyRows<Eigen::Vector4d>(r, k0);
      for (; r < N; ++r) applyWyRows<double>(r, k0);
    }
  }

  // Rows r .. r + kRows - 1 of J <- J (I - V T V^T), with the block's four reflectors from k0 on.
  // V_ is zero above its diagonal, so columns of J before k0 are untouched. Rows is a packet of
  // four rows (Eigen::Vector4d) or one row (double: Eigen's 1 x 1 blocks of a larger matrix gave
  // wrong results here with NDEBUG).
  template <typename Rows>
  void applyWyRows(int r, int k0) {
    Rows w0 = zero<Rows>(), w1 = zero<Rows>(), w2 = zero<Rows>(), w3 = zero<Rows>();
    for (int j = k0; j < N; ++j) {
      const Rows c = rowsOf<Rows>(r, j);
      w0 += V_(j, k0) * c;
      w1 += V_(j, k0 + 1) * c;
      w2 += V_(j, k0 + 2) * c;
      w3 += V_(j, k0 + 3) * c;
    }
    const auto& T = wy_t_;
    const Rows t3 = T(0, 3) * w0 + T(1, 3) * w1 + T(2, 3) * w2 + T(3, 3) * w3;
    const Rows t2 = T(0, 2) * w0 + T(1, 2) * w1 + T(2, 2) * w2;
    const Rows t1 = T(0, 1) * w0 + T(1, 1) * w1;
    const Rows t0 = T(0, 0) * w0;
    for (int j = k0; j < N; ++j) {
      const Rows c = rowsOf<Rows>(r, j) - (V_(j, k0) * t0 + V_(j, k0 + 1) * t1 +
                                           V_(j, k0 + 2) * t2 + V_(j, k0 + 3) * t3);
      setRowsOf(r, j, c);
    }
  }
  template <typename Rows>
  static Rows zero() {
    if constexpr (std::is_same_v<Rows, double>) {
      return 0.0;
    } else {
      return Rows::Zero();
    }
  }
  template <typename Rows>
  Rows rowsOf(int r, int j) const {
    if constexpr (std::is_same_v<Rows, double>) {
      return J_(r, j);
    } else {
      return J_.template block<4, 1>(r, j);
    }
  }
  void setRowsOf(int r, int j, double c) { J_(r, j) = c; }
  void setRowsOf(int r, int j, const Eigen::Vector4d& c) { J_.template block<4, 1>(r, j) = c; }

  // T of reflectors k0 .. k0 + nb - 1: T(i, i) = tau_i, T(0:i, i) = -tau_i T(0:i, 0:i) V^T v_i.
  void compactWyT(int k0, int nb) {
    wy_t_.setZero();
    for (int i = 0; i < nb; ++i) {
      const int ki = k0 + i;
      const double ti = tau_(ki);
      wy_t_(i, i) = ti;
      if (ti == 0.0) continue;
      double vtv[kBlock] = {};
      for (int l = 0; l < i; ++l) {
        vtv[l] = V_.col(k0 + l).tail(N - ki).dot(V_.col(ki).tail(N - ki));
      }
      for (int r = 0; r < i; ++r) {
        double sum = 0.0;
        for (int l = r; l < i; ++l) sum += wy_t_(r, l) * vtv[l];
        wy_t_(r, i) = -ti * sum;
      }
    }
  }

  // Drops hint rows whose multiplier comes out negative until the set is dual feasible (x and u
  // are current for the active set on entry).
  void dropNegativeHintRows(const ProblemType& p) {
    for (;;) {
      int worst = -1;
      double worst_u = 0.0;
      for (int k = 0; k < q_; ++k) {
        if (isInequality(k) && u_(k) < worst_u) {
          worst_u = u_(k);
          worst = k;
        }
      }
      if (worst < 0) return;
      dropFromFactorisation(worst);
      ++warm_updates_;
      solveEqualityConstrained(p);
    }
  }

  // With J^T N_A = [R; 0]: w1 = R^{-T} b_A, x = J1 w1 - J2 J2^T g, u = R^{-1}(w1 + J1^T g).
  void solveEqualityConstrained(const ProblemType& p) {
    for (int i = 0; i < q_; ++i) {
      w_(i) = (active_b_[i] - R_.col(i).head(i).dot(w_.head(i))) * r_inv_diag_(i);
    }
    d_current_ = false;
    d_.noalias() = J_.transpose() * p.g;  // J^T g
    x_.setZero();
    for (int j = 0; j < q_; ++j) x_ += w_(j) * J_.col(j);
    for (int j = q_; j < N; ++j) x_ -= d_(j) * J_.col(j);
    u_.head(q_) = w_.head(q_) + d_.head(q_);
    backSubstitute(u_);
  }

  bool isInequality(int k) const {
    const int id = active_id_[k];
    return id >= ME && row_kind_[id - ME] != RowKind::kEquality;
  }

  // Most violated inequality row (violation / row norm); false when none exceeds the tolerance.
  bool mostViolated(const ProblemType& p, int& row, int& sign) {
    cx_.noalias() = p.C * x_;
    double worst = settings_.tolerance;
    row = kNoRow;
    for (int i = 0; i < MI; ++i) {
      const RowKind kind = row_kind_[i];
      if (kind == RowKind::kIgnored || kind == RowKind::kEquality || row_side_[i] != 0) continue;
      const double inv = row_inv_norm_(i);
      if (kind != RowKind::kUpperOnly) {
        const double v = (p.lb(i) - cx_(i)) * inv;
        if (v > worst) {
          worst = v;
          row = i;
          sign = 1;
        }
      }
      if (kind != RowKind::kLowerOnly) {
        const double v = (cx_(i) - p.ub(i)) * inv;
        if (v > worst) {
          worst = v;
          row = i;
          sign = -1;
        }
      }
    }
    return row != kNoRow;
  }

  // Goldfarb-Idnani main loop over violated inequality rows.
  Status iterate(const ProblemType& p) {
    int row = 0, sign = 1;
    while (mostViolated(p, row, sign)) {
      const int id = ME + row;
      const double b = rhs(p, id, sign);
      loadNormal(p, id, sign);
      double u_new = 0.0;
      for (;;) {
        if (++iterations_ > settings_.max_iterations) return Status::kIterationLimit;
        const bool dependent = computeStep();
        int drop = -1;
        double t1 = kInf;
        for (int k = 0; k < q_; ++k) {
          if (isInequality(k) && r_(k) > 0.0) {
            const double t = u_(k) / r_(k);
            if (t < t1) {
              t1 = t;
              drop = k;
            }
          }
        }
        const double s = n_.dot(x_) - b;
        const double t2 = dependent ? kInf : -s / d2_norm2_;
        if (t1 == kInf && t2 == kInf) return Status::kInfeasible;
        const double t = std::min(t1, t2);
        if (!dependent) x_ += t * z_dir_;
        u_.head(q_) -= t * r_.head(q_);
        u_new += t;
        if (t2 <= t1) {
          addToFactorisation(id, sign, b, u_new);
          break;
        }
        dropFromFactorisation(drop);
      }
    }
    return Status::kOptimal;
  }

  Status run(const ProblemType& p, const ActiveSet<N>* hint) {
    iterations_ = 0;
    warm_updates_ = 0;
    q_ = 0;
    u_.setZero();
    Status status = prepare(p);
    if (status != Status::kOptimal) return status;
    status = installStartingSet(p, hint);
    if (status != Status::kOptimal) return status;
    status = iterate(p);
    if (status == Status::kOptimal && (!x_.allFinite() || !u_.head(q_).allFinite())) {
      status = Status::kNumericalFailure;
    }
    return status;
  }

  Status finish(Status status, Vector& x) {
    status_ = status;
    y_.setZero();
    z_.setZero();
    if (status != Status::kOptimal) {
      x.setZero();
      q_ = 0;
      return status;
    }
    x = x_;
    active_.clear();
    for (int k = 0; k < q_; ++k) {
      const int id = active_id_[k];
      const double m = active_sign_[k] > 0 ? -u_(k) : u_(k);
      if (id < ME) {
        y_(id) = m;
        continue;
      }
      const int i = id - ME;
      z_(i) = m;
      const Bound side = row_kind_[i] == RowKind::kEquality
                             ? Bound::kEquality
                             : (active_sign_[k] > 0 ? Bound::kLower : Bound::kUpper);
      active_.rows[active_.size++] = ActiveRow{i, side};
    }
    return status;
  }

  Settings settings_{};
  Status status_ = Status::kNumericalFailure;
  int iterations_ = 0;
  int warm_updates_ = 0;
  bool warm_used_ = false;
  bool fell_back_ = false;

  Matrix L_ = Matrix::Zero();  // Cholesky factor, H = L L^T (lower triangle used)
  Matrix J_ = Matrix::Zero();  // J = L^{-T} Q
  Matrix R_ = Matrix::Zero();  // upper triangular, top-left q_ x q_ used
  int q_ = 0;                  // active-set size
  std::array<int, N> active_id_{};
  std::array<std::int8_t, N> active_sign_{};
  std::array<double, N> active_b_{};
  Vector u_ = Vector::Zero();  // multipliers of the active positions (GI sign convention)
  Vector x_ = Vector::Zero();
  Vector n_ = Vector::Zero();
  Vector d_ = Vector::Zero();
  Vector z_dir_ = Vector::Zero();
  Vector r_ = Vector::Zero();
  Vector w_ = Vector::Zero();
  Vector tmp_ = Vector::Zero();
  Vector r_inv_diag_ = Vector::Zero();  // 1 / R(k, k)
  bool d_current_ = false;              // d_ holds J^T n_ for the current J
  double d2_norm2_ = 0.0;

  std::array<RowKind, MI> row_kind_{};
  std::array<std::int8_t, MI> row_side_{};  // 0 inactive, +1 lower active, -1 upper active
  Eigen::Matrix<double, MI, 1> row_inv_norm_ = Eigen::Matrix<double, MI, 1>::Zero();
  Eigen::Matrix<double, MI, 1> row_norm2_ = Eigen::Matrix<double, MI, 1>::Zero();
  Vector l_inv_diag_ = Vector::Zero();  // 1 / L(k, k)
  // Householder block of the starting active set: reflector k is I - tau_k v_k v_k^T, with v_k in
  // V_.col(k) (v_k(k) = 1, zero above).
  static constexpr int kBlock = 4;        // reflectors per compact-WY block in formJ
  static constexpr int kBlockedMinN = 8;  // smaller problems form J reflector by reflector
  Eigen::Matrix<double, N, N + kBlock> V_ = Eigen::Matrix<double, N, N + kBlock>::Zero();
  Vector tau_ = Vector::Zero();
  Eigen::Matrix<double, kBlock, kBlock> wy_t_ = Eigen::Matrix<double, kBlock, kBlock>::Zero();
  Eigen::Matrix<double, N, ME> eq_cols_ = Eigen::Matrix<double, N, ME>::Zero();  // L^{-1} A_eq^T
  Eigen::Matrix<double, ME, 1> eq_w_ = Eigen::Matrix<double, ME, 1>::Zero();
  Eigen::Matrix<double, ME, N> eq_rows_ = Eigen::Matrix<double, ME, N>::Zero();  // A_eq L^{-T}
  std::array<int, ME + MI> dependent_{};  // dependent (redundant or inconsistent) equalities
  int num_dependent_ = 0;
  Eigen::Matrix<double, MI, 1> cx_ = Eigen::Matrix<double, MI, 1>::Zero();

  ActiveSet<N> active_{};
  ActiveSet<N> hint_{};
  Eigen::Matrix<double, ME, 1> y_ = Eigen::Matrix<double, ME, 1>::Zero();
  Eigen::Matrix<double, MI, 1> z_ = Eigen::Matrix<double, MI, 1>::Zero();
};

}  // namespace bimanual::qp
