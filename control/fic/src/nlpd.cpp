// NLPD of eq. 13: docs/nlpd.md has the reading of the formula and the phase logic.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "bimanual/control/fic/nlpd.hpp"

namespace bimanual::fic {
namespace {

constexpr double kPi = std::numbers::pi;
const double kTanhPi = std::tanh(kPi);
const double kLogCoshPi = std::log(std::cosh(kPi));

}  // namespace

NlpdShape::NlpdShape(double e_max, double d, double xi)
    : kp_(e_max / d),
      d_(d),
      xi_(xi),
      e_max_(e_max),
      e0_(xi * e_max),
      lambda_(e_max - xi * e_max),
      width_((1.0 - xi) * d) {
  v_band_start_ = 0.5 * kp_ * (xi * d) * (xi * d);
  // int over the band of (E0 + Lambda sigma) = width (E0 + Lambda / 2): sigma is odd about u = 1/2.
  v_band_end_ = v_band_start_ + width_ * (e0_ + 0.5 * lambda_);
}

double NlpdShape::force(double x) const {
  const double a = std::abs(x);
  if (a <= xi_ * d_) return kp_ * x;
  if (a >= d_) return std::copysign(e_max_, x);
  const double u = (a - xi_ * d_) / width_;
  const double sigma = (std::tanh(2.0 * kPi * u - kPi) + kTanhPi) / (2.0 * kTanhPi);
  return std::copysign(e0_ + lambda_ * sigma, x);
}

double NlpdShape::potential(double x) const {
  const double a = std::abs(x);
  if (a <= xi_ * d_) return 0.5 * kp_ * a * a;
  if (a >= d_) return v_band_end_ + e_max_ * (a - d_);
  const double s = a - xi_ * d_;  // distance into the band
  // int_0^s sigma = [(w / 2pi) (ln cosh(2 pi s / w - pi) - ln cosh(pi)) + tanh(pi) s]
  //                 / (2 tanh(pi))
  const double y = 2.0 * kPi * s / width_ - kPi;
  const double int_sigma =
      (width_ / (2.0 * kPi) * (std::log(std::cosh(y)) - kLogCoshPi) + kTanhPi * s) /
      (2.0 * kTanhPi);
  return v_band_start_ + e0_ * s + lambda_ * int_sigma;
}

double NlpdShape::stiffness(double x) const {
  const double a = std::abs(x);
  if (a <= xi_ * d_) return kp_;
  if (a >= d_) return 0.0;
  const double y = 2.0 * kPi * (a - xi_ * d_) / width_ - kPi;
  const double sech = 1.0 / std::cosh(y);
  return lambda_ / (2.0 * kTanhPi) * (2.0 * kPi / width_) * sech * sech;
}

Nlpd::Nlpd(const SaturationParams& p, double xi, int blend_cycles)
    : shape_(p.f, p.d, xi), kd_(p.kd()), blend_cycles_(std::max(1, blend_cycles)) {
  reset(0.0);
}

void Nlpd::reset(double err) {
  phase_ = NlpdPhase::kDivergence;
  branch_ = Branch{err, shape_.potential(err)};
  m_ = err;
  f_m_ = c_ = h_m_ = 0.0;
  x_prev_ = err;
  spring_ = shape_.force(err);
  stored_ = branch_.H_s;
}

// E plus the fading offset, kept within +-E_max (the bound holds on every branch).
double Nlpd::branchForce(const Branch& b, double x) const {
  const double e_max = shape_.eMax();
  return std::clamp(shape_.force(x) + b.dF * blendWeight(b), -e_max, e_max);
}

double Nlpd::branchStorage(const Branch& b, double x) const {
  return b.H_s + shape_.potential(x) - shape_.potential(b.x_s) + b.work;
}

// The blend force (applied minus E) acted over the step x_prev -> x: add its work, then fade.
// A blend that would take the storage below zero ends here (the only place a force step can
// remain).
void Nlpd::advanceBlend(double x) {
  Branch& b = branch_;
  if (b.cycles_left <= 0) return;
  b.work += (spring_ - shape_.force(x_prev_)) * (x - x_prev_);
  --b.cycles_left;
  if (branchStorage(b, x) < 0.0) b.cycles_left = 0;
}

double Nlpd::lineStorage(double x) const {
  // H_m - P(m) + P(x), P(x) = F_m (x - c)^2 / (2 (m - c)).
  const double k = f_m_ / (m_ - c_);
  return h_m_ - 0.5 * k * ((m_ - c_) * (m_ - c_) - (x - c_) * (x - c_));
}

bool Nlpd::startConvergence(double x, double F, double H) {
  // Line through (x, F) with its zero at c = x - span; printed: span = x/2 (docs/nlpd.md).
  double span = 0.5 * x;
  const double min_span = F / (kPi * shape_.kp());
  if (std::abs(min_span) > std::abs(span)) span = min_span;
  if (0.5 * F * span > H) return false;
  phase_ = NlpdPhase::kConvergence;
  m_ = x;
  f_m_ = F;
  h_m_ = H;
  c_ = x - span;
  ++switches_;
  return true;
}

void Nlpd::startBranch(double x, double F, double H) {
  phase_ = NlpdPhase::kDivergence;
  const double dF = F - shape_.force(x);
  branch_ = Branch{x, H, dF, 0.0, dF != 0.0 ? blend_cycles_ : 0};
  ++switches_;
}

double Nlpd::update(double x, double vel) {
  const double xdot = -vel;
  if (phase_ == NlpdPhase::kDivergence) {
    advanceBlend(x);
    const double F = branchForce(branch_, x);
    const double H = branchStorage(branch_, x);
    if (x * xdot < 0.0 && F * x > 0.0 && H > 0.0) startConvergence(x, F, H);  // may decline
    spring_ = F;
    stored_ = H;
  } else if (x * m_ > 0.0 && std::abs(x) >= std::abs(m_)) {
    // Back up the line past x_max: the line meets the suspended branch there.
    phase_ = NlpdPhase::kDivergence;
    ++switches_;
    spring_ = branchForce(branch_, x);
    stored_ = branchStorage(branch_, x);
  } else {
    const double F = lineForce(x);
    const double H = lineStorage(x);
    const double span = m_ - c_;
    const double to_zero = (x - c_) / span;  // 1 at x_max, 0 at the line's zero
    const double v_ref = std::abs(span) * std::sqrt(f_m_ / span);  // undamped unit mass at the zero
    const bool stalled = std::abs(to_zero) < 0.02 && std::abs(xdot) < 0.02 * v_ref;
    if (x * m_ <= 0.0 || x * xdot > 0.0 || stalled) startBranch(x, F, H);
    spring_ = F;
    stored_ = H;
  }
  x_prev_ = x;
  return spring_ - kd_ * vel;
}

}  // namespace bimanual::fic
