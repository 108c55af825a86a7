// Non-linear PD of the Fractal Impedance Controller, one dimension (paper eq. 13), and its 6-D
// stack.
//
// ---- Reading of eq. 13's saturation curve E(x) (x = err = alpha_d - alpha)
// ----------------------- As printed, E = Lambda/2 (tanh((x - x_b)/(S x_b) + pi) + 1) + E0 beyond
// xi d, with Lambda = E_max - E0, E0 = xi k_p d, S = (1 - xi) d / (2 pi). The argument is not
// dimensionless (1/m) and the "+pi" puts E at ~E_max right at x = xi d (a jump of ~Lambda). S's 2
// pi shows the intent: the tanh argument sweeps [-pi, pi] while |x| goes from xi d to d. We
// implement
//   |x| <= xi d      : E = k_p x
//   xi d < |x| < d   : E = sign(x) (E0 + Lambda sigma(u)),  u = (|x| - xi d) / ((1 - xi) d) in
//   (0,1)
//                      sigma(u) = (tanh(2 pi u - pi) + tanh(pi)) / (2 tanh(pi))
//   |x| >= d         : E = sign(x) E_max
// sigma is the printed (tanh(.) + 1)/2 renormalised by tanh(pi) = 0.99627 so that E is exactly
// continuous at xi d (E0) and at d (E_max); the correction is 0.19 % of Lambda. E is odd, monotone,
// |E| <= E_max, and E_max = f (Table I: the force limit). Its slope drops at xi d (to 0.023 k_p),
// peaks at pi k_p in the middle of the band and returns to ~0 at d: the printed tanh profile.
//
// ---- Phases (Tiseo et al.'s FIC) and how they are made bumpless and passive
// ---------------------- Divergence (|x| growing, x * dx/dt > 0): the spring follows E(x), storing
// V_E(x) = int_0^x E. Convergence (returning): at the turning point x_max the spring switches to
// eq. 13's line
//   L(x) = 2 E(x_max) / x_max (x - x_max / 2),
// which passes through (x_max, E(x_max)) (no force jump at the switch) and stores only
// E(x_max) x_max / 4 <= V_E(x_max): the excess is dropped, so the return releases less energy than
// the divergence stored. In an undamped loop the mass arrives at the target at rest. What eq. 13
// leaves open, and how it is handled here:
//  - moving away again while on the line, still beyond x_max: the line meets E at x_max; the
//  previous
//    divergence branch resumes there (bumpless: same force, same storage at x_max);
//  - moving away again inside (0, x_max), or crossing the target: divergence restarts on E(x) (as
//  in
//    Tiseo's FIC, which is what makes the target the only resting point). eq. 13 would jump from
//    the line's force to E there; instead the difference dF = L(x_s) - E(x_s) fades out linearly
//    over blend_cycles control cycles (default 10 = 10 ms at 1 kHz): F = E(x) + dF w_n, w_n: 1 ->
//    0;
//  - the return stalls if the loop is overdamped on the line (the line's zero x_max/2 is an
//    equilibrium): when the error creeps to within 2 % of the line's zero at under 2 % of the speed
//    an undamped unit mass would have there, divergence restarts on E the same way;
//  - a line that starts during a blend (not on E) is kept no stiffer than pi k_p (E's stiffest
//  point)
//    by moving its zero past x_max/2, and must not store more than H; if both cannot hold, the law
//    stays on the divergence branch. Lines that start on E are the printed ones (2 E(x)/x <= 2.04
//    k_p, and E(x) x / 4 <= V_E(x) for every x).
// Passivity bookkeeping: H (storedEnergy()) is the potential of the current branch: V_E plus an
// offset on E, the line's quadratic on the line; the blend's work is accumulated each cycle and, if
// a blend would take H below zero, the blend ends there. Every switch keeps H continuous, so
// without damping K + H is conserved up to the discretisation, and with damping it decays. The
// passivity test adds H to the kinetic energy. Sampling: switches are taken at the first sample
// that shows them, so x_max is the error of the first returning sample (the force is continuous
// there by construction).
#pragma once

#include <cstdint>

#include "bimanual/control/fic/fic_params.hpp"
#include "bimanual/control/spatial.hpp"

namespace bimanual::fic {

// The curve E(x) of eq. 13 (reading above), its potential and its slope.
class NlpdShape {
 public:
  NlpdShape() : NlpdShape(1.0, 1.0, 0.9) {}
  NlpdShape(double e_max, double d, double xi);

  double force(double x) const;      // E(x), odd
  double potential(double x) const;  // V_E(x) = int_0^x E(s) ds, even, >= 0
  double stiffness(double x) const;  // dE/dx (one-sided at the band edges: inner side)
  double kp() const { return kp_; }
  double d() const { return d_; }
  double xi() const { return xi_; }
  double eMax() const { return e_max_; }

 private:
  double kp_, d_, xi_, e_max_, e0_, lambda_, width_, v_band_start_, v_band_end_;
};

enum class NlpdPhase : std::uint8_t { kDivergence, kConvergence };

class Nlpd {
 public:
  Nlpd() { reset(0.0); }
  Nlpd(const SaturationParams& p, double xi, int blend_cycles = 10);

  // Divergence on E from `err`, storage V_E(err). Call at init and whenever the target is re-set.
  void reset(double err);

  // One control step. err = alpha_d - alpha, vel = d alpha/dt (the error rate is taken as -vel).
  // Returns F_k - k_d vel.
  double update(double err, double vel);

  double springForce() const { return spring_; }   // F_k of the last update
  double storedEnergy() const { return stored_; }  // H of the last update (J or J/rad)
  NlpdPhase phase() const { return phase_; }
  double errorMax() const { return m_; }  // x_max of the current / last convergence line
  const NlpdShape& shape() const { return shape_; }
  double kd() const { return kd_; }
  std::uint32_t phaseSwitches() const { return switches_; }
  bool blending() const { return phase_ == NlpdPhase::kDivergence && branch_.cycles_left > 0; }

 private:
  struct Branch {  // divergence branch: E, an energy offset, and a fading force offset
    double x_s = 0.0, H_s = 0.0;  // storage H_s at x_s (plus V_E(x) - V_E(x_s))
    double dF = 0.0, work = 0.0;  // blend force offset and the work it has absorbed so far
    int cycles_left = 0;          // blend weight w = cycles_left / blend_cycles
  };
  double branchForce(const Branch& b, double x) const;
  double branchStorage(const Branch& b, double x) const;
  double blendWeight(const Branch& b) const { return double(b.cycles_left) / blend_cycles_; }
  double lineForce(double x) const { return f_m_ * (x - c_) / (m_ - c_); }
  double lineStorage(double x) const;
  bool startConvergence(double x, double F, double H);
  void startBranch(double x, double F, double H);
  void advanceBlend(double x);

  NlpdShape shape_;
  double kd_ = 0.0;
  int blend_cycles_ = 10;
  double x_prev_ = 0.0;
  NlpdPhase phase_ = NlpdPhase::kDivergence;
  Branch branch_;                                     // active in divergence, kept while converging
  double m_ = 0.0, f_m_ = 0.0, c_ = 0.0, h_m_ = 0.0;  // convergence line
  double spring_ = 0.0, stored_ = 0.0;
  std::uint32_t switches_ = 0;
};

// Six decoupled NLPDs, [angular; linear].
class Nlpd6 {
 public:
  Nlpd6() = default;
  Nlpd6(const CartesianGains& g, double xi) {
    for (int i = 0; i < 6; ++i) dim_[i] = Nlpd(g.dim(i), xi);
  }
  void reset(const Vector6& err) {
    for (int i = 0; i < 6; ++i) dim_[i].reset(err[i]);
  }
  Vector6 update(const Vector6& err, const Vector6& vel) {
    Vector6 out;
    for (int i = 0; i < 6; ++i) out[i] = dim_[i].update(err[i], vel[i]);
    return out;
  }
  double storedEnergy() const {
    double h = 0.0;
    for (const Nlpd& n : dim_) h += n.storedEnergy();
    return h;
  }
  const Nlpd& dim(int i) const { return dim_[i]; }

 private:
  Nlpd dim_[6];
};

}  // namespace bimanual::fic
