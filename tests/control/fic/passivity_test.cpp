// Passivity of the saturated PD (eq. 12) and the NLPD (eq. 13) on a 1-DoF unit mass with no
// external input, stepped at 1 ms with semi-implicit (symplectic) Euler as the real loop is:
//   F_n = law(err_n = -alpha_n, v_n);  v_{n+1} = v_n + dt F_n / m;
//   alpha_{n+1} = alpha_n + dt v_{n+1}.
//
// Energy checked. The continuous-time energy is K + H, K = m v^2 / 2 and H the controller's stored
// potential (PD: V(err) of saturated_pd.hpp; NLPD: storedEnergy(), the potential of the branch it
// is on, see docs/nlpd.md). Symplectic Euler does not conserve K + H even for a plain linear
// spring: it oscillates by ~omega dt relative (1.6 % here), both up and down, with no drift. What
// it conserves exactly, for a linear spring and for a constant force, is the modified ("shadow")
// energy
//   H~ = K + H + (dt / 2) f_s v,     f_s = spring force on the mass,
// (substitute the update: H~_{n+1} = H~_n identically). So we check H~: undamped it must stay
// constant up to the O(dt^2) errors where a sample straddles a kink of the law (|x| = xi d, d, a
// phase switch) or where the law is curved (the tanh band); damped it must decrease. "Never gains
// energy" is asserted as
//   max_n H~_n <= H~_0 (1 + (omega_max dt)^2)   over 10^6 steps,
// omega_max^2 = (stiffest slope of the law) / m (k_p for the PD, pi k_p for the NLPD), i.e. within
// the discretisation band, at every sample of 10^6 (so a drift, however slow, would have to stay
// inside that band for 1000 s of simulated time; an energy-creating law leaves it fast: before the
// line-stiffness guard (docs/nlpd.md), the NLPD reached 4000 x H~_0 within 5000 steps). The NLPD's
// bumpless blends (docs/nlpd.md) fade a force offset over 10 cycles: a time-varying force, for
// which the (dt/2) f_s v term is not the conserved correction: samples inside a blend are left out,
// and after a blend H~ may sit higher by one blend's O(dt) term, (dt/2) |dF| |v| <= dt f v_max.
// That is a bookkeeping offset, not a gain: it does not accumulate, which the second check shows
// (the largest excess in the last tenth of the run is not above the largest in the first tenth, up
// to the band).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "bimanual/control/fic/fic_params.hpp"
#include "bimanual/control/fic/nlpd.hpp"
#include "bimanual/control/fic/saturated_pd.hpp"

namespace bimanual::fic {
namespace {

constexpr double kDt = 1e-3;
constexpr double kMass = 1.0;
constexpr int kSteps = 1000000;

struct RunResult {
  double H0 = 0.0, max_excess = 0.0, first_tenth_excess = 0.0, last_tenth_excess = 0.0;
  double plain_max_rel_excess = 0.0, final_err = 0.0, final_v = 0.0, final_energy = 0.0;
};

template <class Law>
RunResult run(Law& law, double err0, double v0) {
  RunResult r;
  double alpha = -err0, v = v0;
  double plain0 = 0.0;
  for (int n = 0; n < kSteps; ++n) {
    const double err = -alpha;
    const double F = law.force(err, v);
    const double fs = law.spring();
    const double K = 0.5 * kMass * v * v;
    const double shadow = K + law.stored() + 0.5 * kDt * fs * v;
    if (n == 0) {
      r.H0 = shadow;
      plain0 = K + law.stored();
    }
    if (!law.blending()) {
      r.max_excess = std::max(r.max_excess, shadow - r.H0);
      if (n < kSteps / 10) r.first_tenth_excess = std::max(r.first_tenth_excess, shadow - r.H0);
      if (n >= kSteps - kSteps / 10) {
        r.last_tenth_excess = std::max(r.last_tenth_excess, shadow - r.H0);
      }
    }
    r.plain_max_rel_excess =
        std::max(r.plain_max_rel_excess, (K + law.stored() - plain0) / std::max(plain0, 1e-300));
    v += kDt * F / kMass;
    alpha += kDt * v;
    r.final_energy = shadow;
  }
  r.final_err = -alpha;
  r.final_v = v;
  return r;
}

// Uniform adaptors for the two laws.
struct PdLaw {
  SaturatedPd pd;
  double last_err = 0.0;
  double force(double err, double v) {
    last_err = err;
    return pd.force(err, v);
  }
  double spring() const { return pd.spring(last_err); }
  double stored() const { return pd.potential(last_err); }
  bool blending() const { return false; }
};
struct NlpdLaw {
  Nlpd nlpd;
  double force(double err, double v) { return nlpd.update(err, v); }
  double spring() const { return nlpd.springForce(); }
  double stored() const { return nlpd.storedEnergy(); }
  bool blending() const { return nlpd.blending(); }
};

struct Case {
  const char* name;
  SaturationParams p;
};

std::vector<Case> cases() {
  const FicParams fp;
  std::vector<Case> c = {{"cartesian.linear", fp.cartesian.linear},
                         {"cartesian.angular", fp.cartesian.angular},
                         {"relative.linear", fp.relative.linear},
                         {"joint", fp.joint}};
  for (std::size_t i = 0, n = c.size(); i < n; ++i) {
    Case undamped = c[i];
    undamped.p.zeta = 0.0;
    if (c[i].p.zeta != 0.0) c.push_back({c[i].name, undamped.p});
  }
  return c;
}

void checkPassive(const RunResult& r, double stiffest, double blend_term, const char* what) {
  const double band = stiffest / kMass * kDt * kDt;
  EXPECT_LE(r.max_excess, band * r.H0 + blend_term + 1e-15) << what;
  EXPECT_LE(r.last_tenth_excess, r.first_tenth_excess + band * r.H0 + 1e-15) << what;
  EXPECT_TRUE(std::isfinite(r.final_energy)) << what;
}

TEST(Passivity, SaturatedPdNeverGainsEnergy) {
  double worst = 0.0;
  for (const Case& c : cases()) {
    for (double e0 : {0.001, 0.3, 0.92, 0.97, 1.0, 1.2, 4.0}) {
      for (double v0 : {0.0, 0.5, -2.0}) {
        PdLaw law{SaturatedPd(c.p)};
        const double err0 = e0 * c.p.d, vel0 = v0 * std::sqrt(c.p.kp()) * c.p.d;
        const RunResult r = run(law, err0, vel0);
        char what[160];
        std::snprintf(what, sizeof what, "%s err0=%g d v0=%g: H0=%.6g max excess %.3g", c.name, e0,
                      v0, r.H0, r.max_excess);
        checkPassive(r, c.p.kp(), 0.0, what);
        worst = std::max(worst, r.max_excess / r.H0);
      }
    }
  }
  RecordProperty("worst_relative_excess", std::to_string(worst));
  std::printf("PD worst relative shadow-energy excess: %.3g\n", worst);
}

TEST(Passivity, NlpdNeverGainsEnergy) {
  double worst = 0.0, worst_plain = 0.0;
  for (const Case& c : cases()) {
    for (double e0 : {0.001, 0.3, 0.92, 0.97, 1.0, 1.2, 4.0}) {
      for (double v0 : {0.0, 0.5, -2.0}) {
        NlpdLaw law{Nlpd(c.p, 0.9)};
        const double err0 = e0 * c.p.d, vel0 = v0 * std::sqrt(c.p.kp()) * c.p.d;
        law.nlpd.reset(err0);
        const RunResult r = run(law, err0, vel0);
        char what[200];
        std::snprintf(what, sizeof what, "%s zeta=%g err0=%g d v0=%g: H0=%.6g max excess %.3g",
                      c.name, c.p.zeta, e0, v0, r.H0, r.max_excess);
        // One blend's O(dt) term (see above), |dF| <= 2 f, |v| <= sqrt(2 H~0 / m).
        const double blend_term = kDt * c.p.f * std::sqrt(2.0 * r.H0 / kMass);
        checkPassive(r, std::numbers::pi * c.p.kp(), blend_term, what);
        worst = std::max(worst, r.max_excess / r.H0);
        worst_plain = std::max(worst_plain, r.plain_max_rel_excess);
        if (c.p.zeta > 0.0) {
          // Damped: the mass comes to rest at the target (no spurious equilibrium). H keeps the
          // energy the phase switches dropped, so it is not ~0 at rest; the motion is.
          EXPECT_LT(std::abs(r.final_err), 1e-6 * c.p.d) << what;
          EXPECT_LT(std::abs(r.final_v), 1e-6 * c.p.d) << what;
        }
      }
    }
  }
  RecordProperty("worst_relative_excess", std::to_string(worst));
  std::printf("NLPD worst relative shadow-energy excess: %.3g (plain K+H: %.3g)\n", worst,
              worst_plain);
}

}  // namespace
}  // namespace bimanual::fic
