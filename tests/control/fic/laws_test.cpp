// The mono-dimensional laws against their formulas: saturated PD (eq. 12) and NLPD (eq. 13, with
// the reading documented in docs/nlpd.md): values at and around every switching point, saturation,
// odd symmetry, continuity, monotonicity, and bumpless phase switches.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "bimanual/control/fic/fic_params.hpp"
#include "bimanual/control/fic/nlpd.hpp"
#include "bimanual/control/fic/saturated_pd.hpp"
#include "error_of.hpp"

namespace bimanual::fic {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(FicParams, DefaultsAreTableI) {
  const FicParams p;
  EXPECT_EQ(p.cartesian.linear.f, 20.0);
  EXPECT_EQ(p.cartesian.linear.d, 0.08);
  EXPECT_EQ(p.cartesian.linear.zeta, 0.8);
  EXPECT_EQ(p.cartesian.angular.f, 2.0);
  EXPECT_DOUBLE_EQ(p.cartesian.angular.d, 8.0 * kPi / 180.0);
  EXPECT_EQ(p.cartesian.angular.zeta, 0.2);
  EXPECT_EQ(p.relative.linear.f, 50.0);
  EXPECT_EQ(p.relative.linear.d, 0.05);
  EXPECT_EQ(p.relative.linear.zeta, 0.4);
  EXPECT_EQ(p.relative.angular.f, 5.0);
  EXPECT_DOUBLE_EQ(p.relative.angular.d, 5.0 * kPi / 180.0);
  EXPECT_EQ(p.relative.angular.zeta, 0.1);
  EXPECT_EQ(p.joint.f, 0.3);
  EXPECT_DOUBLE_EQ(p.joint.d, 10.0 * kPi / 180.0);
  EXPECT_EQ(p.joint.zeta, 0.0);
  EXPECT_EQ(p.xi, 0.9);
  EXPECT_NO_THROW(validate(p));
}

TEST(FicParams, ValidationNamesTheField) {
  FicParams p;
  p.relative.linear.d = 0.0;
  EXPECT_NE(bimanual::test::errorOf([&] { validate(p); }).find("relative.linear"),
            std::string::npos);
  p = FicParams{};
  p.xi = 1.0;
  EXPECT_NE(bimanual::test::errorOf([&] { validate(p); }).find("xi"), std::string::npos);
  p = FicParams{};
  p.joint.zeta = -0.1;
  EXPECT_NE(bimanual::test::errorOf([&] { validate(p); }).find("joint"), std::string::npos);
}

// ---- eq. 12 -------------------------------------------------------------------------------------

TEST(SaturatedPd, GainsAreThePaperFormulas) {
  const SaturationParams p{20.0, 0.08, 0.8};
  const SaturatedPd pd(p);
  EXPECT_DOUBLE_EQ(pd.kp, 250.0);
  EXPECT_DOUBLE_EQ(pd.kd, 2.0 * 0.8 * std::sqrt(250.0));
}

TEST(SaturatedPd, ValuesAroundTheSaturationPoint) {
  const SaturatedPd pd(SaturationParams{20.0, 0.08, 0.8});
  const double d = 0.08, eps = 1e-9;
  for (double s : {1.0, -1.0}) {
    EXPECT_DOUBLE_EQ(pd.spring(s * 0.5 * d), s * 10.0);
    EXPECT_NEAR(pd.spring(s * (d - eps)), s * 20.0, 250.0 * eps * 1.01);  // k_p (d - eps)
    EXPECT_DOUBLE_EQ(pd.spring(s * d), s * 20.0);                         // the "else" branch
    EXPECT_DOUBLE_EQ(pd.spring(s * (d + eps)), s * 20.0);
    EXPECT_DOUBLE_EQ(pd.spring(s * 10.0 * d), s * 20.0);  // capped at f
  }
  EXPECT_EQ(pd.spring(0.0), 0.0);
  // Damping acts on the measured rate.
  EXPECT_DOUBLE_EQ(pd.force(0.01, 0.5), 250.0 * 0.01 - pd.kd * 0.5);
  EXPECT_DOUBLE_EQ(pd.force(1.0, -0.5), 20.0 + pd.kd * 0.5);
}

TEST(SaturatedPd, OddContinuousAndItsPotentialIntegratesTheSpring) {
  const SaturatedPd pd(SaturationParams{0.3, 10.0 * kPi / 180.0, 0.0});
  for (int i = -3000; i <= 3000; ++i) {
    const double x = i * 1e-4;
    EXPECT_DOUBLE_EQ(pd.spring(-x), -pd.spring(x));
    EXPECT_LE(std::abs(pd.spring(x)), 0.3);
    const double h = 1e-7;
    EXPECT_NEAR((pd.potential(x + h) - pd.potential(x - h)) / (2 * h), pd.spring(x), 1e-6);
    EXPECT_LE(std::abs(pd.spring(x + 1e-4) - pd.spring(x)), pd.kp * 1e-4 * (1 + 1e-9));
  }
}

TEST(SaturatedPd6, DimensionsUseTheirOwnParameters) {
  const SaturatedPd6 pd(FicParams{}.relative);
  Vector6 err, vel = Vector6::Zero();
  err << 0.01, 1.0, -1.0, 0.01, 1.0, -1.0;
  const Vector6 F = pd.force(err, vel);
  EXPECT_NEAR(F[0], 5.0 / (5.0 * kPi / 180.0) * 0.01, 1e-12);
  EXPECT_EQ(F[1], 5.0);
  EXPECT_EQ(F[2], -5.0);
  EXPECT_NEAR(F[3], 50.0 / 0.05 * 0.01, 1e-12);
  EXPECT_EQ(F[4], 50.0);
  EXPECT_EQ(F[5], -50.0);
}

// ---- eq. 13: the curve E ------------------------------------------------------------------------

// The curve as the test reads the paper, written independently of the implementation.
double referenceE(double x, double f, double d, double xi) {
  const double kp = f / d, E0 = xi * f, L = f - E0, a = std::abs(x);
  if (a <= xi * d) return kp * x;
  if (a >= d) return std::copysign(f, x);
  const double S = (1.0 - xi) * d / (2.0 * kPi);
  const double arg = (a - xi * d) / S - kPi;  // sweeps [-pi, pi] over the band
  return std::copysign(E0 + L * (std::tanh(arg) + std::tanh(kPi)) / (2.0 * std::tanh(kPi)), x);
}

class NlpdShapeTest : public ::testing::TestWithParam<SaturationParams> {};

TEST_P(NlpdShapeTest, MatchesTheFormulaAtAndAroundEverySwitchingPoint) {
  const SaturationParams p = GetParam();
  const NlpdShape E(p.f, p.d, 0.9);
  const double d = p.d, kp = p.f / p.d, xi = 0.9;
  for (double s : {1.0, -1.0}) {
    // Linear part, and the first switching point xi d.
    EXPECT_DOUBLE_EQ(E.force(s * 0.5 * d), s * kp * 0.5 * d);
    EXPECT_NEAR(E.force(s * xi * d), s * xi * p.f, 1e-12 * p.f);
    for (double eps : {1e-12, 1e-9, 1e-6}) {
      EXPECT_NEAR(E.force(s * (xi * d - eps * d)), s * kp * (xi * d - eps * d), 1e-12 * p.f);
      // The band starts with slope pi/tanh(pi) sech^2(pi) k_p = 0.0235 k_p (and ends with it).
      EXPECT_NEAR(E.force(s * (xi * d + eps * d)), s * xi * p.f, 0.024 * eps * p.f + 1e-12 * p.f);
    }
    // Middle of the band: E0 + Lambda/2 (the tanh's centre).
    EXPECT_NEAR(E.force(s * 0.95 * d), s * 0.95 * p.f, 1e-12 * p.f);
    // The second switching point d: E_max = f, and flat beyond.
    EXPECT_NEAR(E.force(s * d), s * p.f, 1e-12 * p.f);
    for (double eps : {1e-12, 1e-9, 1e-6}) {
      EXPECT_NEAR(E.force(s * (d - eps * d)), s * p.f, 0.024 * eps * p.f + 1e-12 * p.f);
      EXPECT_EQ(E.force(s * (d + eps * d)), s * p.f);
    }
    EXPECT_EQ(E.force(s * 100.0 * d), s * p.f);
  }
  for (int i = -4000; i <= 4000; ++i) {
    const double x = i * 1.5 * d / 4000.0;
    EXPECT_NEAR(E.force(x), referenceE(x, p.f, d, xi), 1e-12 * p.f) << x;
  }
}

TEST_P(NlpdShapeTest, ContinuousMonotoneBoundedOddAndWithinThePrintedCurve) {
  const SaturationParams p = GetParam();
  const NlpdShape E(p.f, p.d, 0.9);
  const double d = p.d, kp = p.f / p.d;
  const int n = 200000;
  const double h = 2.0 * d / n;
  double prev = E.force(-2.0 * d);
  for (int i = -n + 1; i <= n; ++i) {
    const double x = i * h;
    const double e = E.force(x);
    EXPECT_GE(e, prev) << x;                                               // monotone
    EXPECT_LE(e - prev, kPi / std::tanh(kPi) * kp * h * (1 + 1e-9)) << x;  // Lipschitz: continuous
    EXPECT_LE(std::abs(e), p.f);                                           // bounded by E_max = f
    EXPECT_EQ(E.force(-x), -e);                                            // odd
    prev = e;
    // The printed eq. 13 with its typos fixed (argument (x - xi d)/S - pi), not renormalised:
    // within 0.19 % of Lambda of the implementation.
    const double a = std::abs(x);
    if (a > 0.9 * d && a < d) {
      const double S = 0.1 * d / (2 * kPi);
      const double printed = 0.1 * p.f / 2 * (std::tanh((a - 0.9 * d) / S - kPi) + 1) + 0.9 * p.f;
      EXPECT_NEAR(std::abs(e), printed, 0.0019 * 0.1 * p.f);
    }
  }
}

TEST_P(NlpdShapeTest, PotentialAndStiffnessAreTheIntegralAndDerivative) {
  const SaturationParams p = GetParam();
  const NlpdShape E(p.f, p.d, 0.9);
  const double d = p.d;
  // Potential by trapezoid integration of E.
  double V = 0.0;
  const int n = 400000;
  const double h = 1.3 * d / n;
  for (int i = 1; i <= n; ++i) {
    const double x = i * h;
    V += 0.5 * h * (E.force(x - h) + E.force(x));
    if (i % 1000 == 0) {
      EXPECT_NEAR(E.potential(x), V, 1e-7 * p.f * d) << x;
      EXPECT_DOUBLE_EQ(E.potential(-x), E.potential(x));
    }
  }
  // Known closed values: V(xi d) = k_p (xi d)^2 / 2, V(d) = f d / 2 (the band is symmetric).
  EXPECT_NEAR(E.potential(0.9 * d), 0.5 * p.f / d * 0.81 * d * d, 1e-12 * p.f * d);
  EXPECT_NEAR(E.potential(d), 0.5 * p.f * d, 1e-12 * p.f * d);
  for (double x : {0.3 * d, 0.91 * d, 0.95 * d, 0.99 * d}) {
    const double hh = 1e-7 * d;
    EXPECT_NEAR(E.stiffness(x), (E.force(x + hh) - E.force(x - hh)) / (2 * hh), 1e-5 * p.f / d);
  }
  EXPECT_NEAR(E.stiffness(0.95 * d), kPi * p.f / d / std::tanh(kPi), 1e-9 * p.f / d);
}

INSTANTIATE_TEST_SUITE_P(TableI, NlpdShapeTest,
                         ::testing::Values(FicParams{}.cartesian.linear,
                                           FicParams{}.cartesian.angular,
                                           SaturationParams{40.0, 0.08, 0.8},
                                           SaturationParams{10.0, 0.08, 0.8}));

// ---- eq. 13: the phases -------------------------------------------------------------------------

// Drives the law along a scripted error trajectory x(t) and returns the spring force history.
struct Trace {
  std::vector<double> x, F, H;
  std::vector<NlpdPhase> phase;
};

Trace drive(Nlpd& law, const std::vector<double>& xs, double dt) {
  Trace t;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const double xdot = i == 0 ? 0.0 : (xs[i] - xs[i - 1]) / dt;
    law.update(xs[i], -xdot);  // vel = d alpha/dt = -d err/dt (target fixed)
    t.x.push_back(xs[i]);
    t.F.push_back(law.springForce());
    t.H.push_back(law.storedEnergy());
    t.phase.push_back(law.phase());
  }
  return t;
}

TEST(Nlpd, DivergenceFollowsEAndConvergenceFollowsThePrintedLine) {
  const SaturationParams p = FicParams{}.cartesian.linear;
  for (double m : {0.05, 0.085, 0.095, 0.2, -0.05, -0.095}) {
    Nlpd law(p, 0.9);
    std::vector<double> xs;
    const int n = 2000;
    for (int i = 0; i <= n; ++i) xs.push_back(m * i / n);                 // diverge 0 -> m
    for (int i = 1; i <= n; ++i) xs.push_back(m * (1.0 - 0.75 * i / n));  // return to m/4
    const Trace t = drive(law, xs, 1e-3);
    const NlpdShape E(p.f, p.d, 0.9);
    for (int i = 0; i <= n; ++i) {
      EXPECT_EQ(t.phase[i], NlpdPhase::kDivergence);
      EXPECT_DOUBLE_EQ(t.F[i], E.force(xs[i]));
      EXPECT_DOUBLE_EQ(t.H[i], E.potential(xs[i]));
    }
    // The switch is taken at the first returning sample, which anchors the line (x_max).
    const double m_s = xs[n + 1];
    EXPECT_DOUBLE_EQ(law.errorMax(), m_s);
    for (int i = n + 1; i <= 2 * n; ++i) {
      EXPECT_EQ(t.phase[i], NlpdPhase::kConvergence);
      const double line = 2.0 * E.force(m_s) / m_s * (xs[i] - m_s / 2.0);  // eq. 13, convergence
      EXPECT_NEAR(t.F[i], line, 1e-12 * p.f) << m << " " << xs[i];
    }
    // Energy: the line stores E(m) m / 4 at m, no more than the divergence stored.
    EXPECT_LE(E.force(m_s) * m_s / 4.0, E.potential(m_s));
  }
}

TEST(Nlpd, ThePrintedLineNeverStoresMoreThanTheDivergence) {
  const NlpdShape E(20.0, 0.08, 0.9);
  for (int i = 1; i <= 100000; ++i) {
    const double m = i * 3.0 * 0.08 / 100000;
    EXPECT_LE(E.force(m) * m / 4.0, E.potential(m)) << m;
    EXPECT_LT(2.0 * E.force(m) / m, kPi * E.kp()) << m;  // the line is never stiffer than pi k_p
  }
}

TEST(Nlpd, DivergenceToConvergenceSwitchIsBumpless) {
  const SaturationParams p = FicParams{}.cartesian.linear;
  const NlpdShape E(p.f, p.d, 0.9);
  for (double m : {0.01, 0.072, 0.0721, 0.076, 0.08, 0.3}) {
    Nlpd law(p, 0.9);
    law.update(m, 0.0);  // at m, from rest: divergence on E
    EXPECT_DOUBLE_EQ(law.springForce(), E.force(m));
    const double F_before = law.springForce();
    law.update(m, 1e-9);  // starts returning (err decreasing), same position
    EXPECT_EQ(law.phase(), NlpdPhase::kConvergence);
    EXPECT_DOUBLE_EQ(law.springForce(), F_before);
  }
}

TEST(Nlpd, ConvergenceLineReachesMinusEAtTheTargetAndTheUndampedReturnEndsAtRest) {
  // Undamped unit mass released at m from rest: on the line centred at m/2 it reaches the target
  // with zero velocity (the energy the divergence stored beyond E(m) m/4 was dropped).
  SaturationParams p = FicParams{}.cartesian.linear;
  p.zeta = 0.0;
  Nlpd law(p, 0.9);
  const double m = 0.05, dt = 1e-5;
  double alpha = -m, v = 0.0;  // err = 0 - alpha = m
  law.reset(m);
  double min_err = m;
  for (int i = 0; i < 200000; ++i) {
    const double F = law.update(-alpha, v);
    v += dt * F;
    alpha += dt * v;
    min_err = std::min(min_err, -alpha);
    if (i > 10 && law.phase() == NlpdPhase::kDivergence) break;
  }
  // Half-period of the line oscillator, sqrt(2 k_p) rad/s, brings it to ~0 at ~rest.
  EXPECT_NEAR(min_err, 0.0, 2e-4 * m);
}

TEST(Nlpd, EveryPhaseSwitchIsBumplessOnRandomTrajectories) {
  // At every switch the force is continuous: the sample that switches moves the force by no more
  // than the law's Lipschitz constant L times the error step (a printed-eq.-13 jump, E(x) vs the
  // line, is of the order of f). After a C->D switch the remaining difference fades over 10 cycles,
  // so between samples the force moves by at most L |dx| + 2 f / 10.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const SaturationParams& p : {FicParams{}.cartesian.linear, FicParams{}.cartesian.angular}) {
    Nlpd law(p, 0.9);
    const double L = (kPi + 1.0) * p.kp();
    double x = 0.0, xd = 0.0, prevF = 0.0, prevX = 0.0;
    int switches = 0;
    std::uint32_t prev_switches = 0;
    const double dt = 1e-3;
    for (int i = 0; i < 400000; ++i) {
      xd = std::clamp(xd + 0.05 * u(rng) * p.d, -0.02 * p.d, 0.02 * p.d);  // random excursions
      x = std::clamp(x + xd, -1.5 * p.d, 1.5 * p.d);
      const bool was_blending = law.blending();
      law.update(x, -xd / dt);
      const double F = law.springForce();
      if (i > 0) {
        const double dx_part = L * std::abs(x - prevX) + 1e-9 * p.f;
        if (law.phaseSwitches() != prev_switches) {
          ++switches;
          EXPECT_LE(std::abs(F - prevF), dx_part + (was_blending ? 0.2 * p.f : 0.0)) << i;
        } else {
          EXPECT_LE(std::abs(F - prevF), dx_part + (was_blending ? 0.2 * p.f : 0.0)) << i;
        }
      }
      EXPECT_LE(std::abs(F), p.f * (1 + 1e-12)) << i;  // bounded by E_max on every branch
      EXPECT_GE(law.storedEnergy(), 0.0) << i;
      prev_switches = law.phaseSwitches();
      prevF = F;
      prevX = x;
    }
    EXPECT_GT(switches, 1000);  // the trajectory really exercised the switches
  }
}

TEST(Nlpd, ConvergenceToDivergenceInsideTheLineBlendsIntoE) {
  const SaturationParams p = FicParams{}.cartesian.linear;
  const NlpdShape E(p.f, p.d, 0.9);
  Nlpd law(p, 0.9);
  const double m = 0.06, r = 0.02;  // diverge to m, return to r (< m/2: line force outward), go out
  std::vector<double> xs;
  for (int i = 0; i <= 600; ++i) xs.push_back(m * i / 600.0);
  for (int i = 1; i <= 400; ++i) xs.push_back(m + (r - m) * i / 400.0);
  for (int i = 1; i <= 2000; ++i) xs.push_back(r + 0.07 * i / 2000.0);
  const Trace t = drive(law, xs, 1e-3);
  const double m_s = xs[601];  // first returning sample anchors the line
  auto line = [&](double x) { return 2.0 * E.force(m_s) / m_s * (x - m_s / 2.0); };
  EXPECT_LT(line(r), 0.0);  // below m/2 the line pushes outward
  EXPECT_EQ(t.phase[1000], NlpdPhase::kConvergence);
  EXPECT_NEAR(t.F[1000], line(r), 1e-12);
  // The first outward sample starts divergence on E again, with the line's force there; the
  // difference fades linearly over 10 cycles, after which the force is E exactly.
  const double x_s = xs[1001], dF = line(x_s) - E.force(x_s);
  EXPECT_NEAR(t.F[1001], line(x_s), 1e-12);
  for (std::size_t i = 1001; i < xs.size(); ++i) {
    EXPECT_EQ(t.phase[i], NlpdPhase::kDivergence);
    const int k = static_cast<int>(i - 1001);
    const double w = k < 10 ? 1.0 - k / 10.0 : 0.0;
    EXPECT_NEAR(t.F[i], E.force(xs[i]) + dF * w, 1e-12) << xs[i];
  }
}

TEST(Nlpd, TheOnlyRestingPointIsTheTarget) {
  // Damped unit mass released from many errors and velocities: it settles at the target (no
  // equilibrium at the convergence line's zero x_max / 2, which sits at 0.05 d .. 1 d here, also
  // when the line is overdamped: zeta = 5 still creeps in after 200 s).
  for (double zeta : {0.2, 0.8, 2.0, 5.0}) {
    SaturationParams p = FicParams{}.cartesian.linear;
    p.zeta = zeta;
    for (double e0 : {0.1, 0.5, 0.95, 2.0}) {
      for (double v0 : {0.0, 1.0, -1.0}) {
        Nlpd law(p, 0.9);
        double alpha = -e0 * p.d, v = v0;
        law.reset(-alpha);
        for (int n = 0; n < 200000; ++n) {
          v += 1e-3 * law.update(-alpha, v);
          alpha += 1e-3 * v;
        }
        EXPECT_LT(std::abs(alpha), 1e-4 * p.d) << zeta << " " << e0 << " " << v0;
      }
    }
  }
}

TEST(Nlpd, DampingTermUsesTheMeasuredRate) {
  const SaturationParams p = FicParams{}.cartesian.angular;
  Nlpd law(p, 0.9);
  const double F = law.update(0.01, 0.3);  // err 0.01, rad/s 0.3 towards the target
  EXPECT_DOUBLE_EQ(F, law.springForce() - p.kd() * 0.3);
}

TEST(Nlpd, SixDimensionsUseTheirOwnCurves) {
  const FicParams fp;
  Nlpd6 law(fp.cartesian, fp.xi);
  Vector6 err;
  err << 1.0, -1.0, 0.0, 1.0, -1.0, 0.0;
  const Vector6 F = law.update(err, Vector6::Zero());
  EXPECT_EQ(F[0], 2.0);
  EXPECT_EQ(F[1], -2.0);
  EXPECT_EQ(F[2], 0.0);
  EXPECT_EQ(F[3], 20.0);
  EXPECT_EQ(F[4], -20.0);
}

}  // namespace
}  // namespace bimanual::fic
