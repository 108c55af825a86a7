// Non-linear PD of the Fractal Impedance Controller (paper eq. 13): Nlpd for one dimension, Nlpd6
// for six decoupled ones ([angular; linear]). update(err, vel) returns F_k - k_d vel, with
// err = alpha_d - alpha (m or rad) and vel = d alpha / dt; F_k (N or N*m) follows the saturation
// curve E(err) while the error grows and a line that stores less energy while it returns, so
// |F_k| <= E_max = f (Table I) and the stored energy storedEnergy() never grows without work.
// Phase switches fade any force difference out over blend_cycles. Real-time: no allocation, no
// exception, no I/O.
// derivation: docs/nlpd.md (the reading of eq. 13, the phases, the passivity bookkeeping).
#pragma once

#include <cstdint>

#include "bimanual/control/fic/fic_params.hpp"
#include "bimanual/control/math/spatial.hpp"

namespace bimanual::fic {

// The curve E(x) of eq. 13 (docs/nlpd.md), its potential and its slope.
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
