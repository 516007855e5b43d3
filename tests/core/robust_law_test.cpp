// SPDX-License-Identifier: Apache-2.0
// AMLFC's robust law (core/robust_law.hpp): each modification against an analytic case, the slope
// bound by finite differences of U, and the paper law unchanged by the options.
#include "amlfc/core/robust_law.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "amlfc/core/amlfc.hpp"

namespace amlfc::core {
namespace {

using P = AmlfcParams<double, 5, 5>;
using S = AmlfcState<double, 5, 5>;

/// The paper's law (eq. 12-13), which the robust law is compared with; the default is the robust one.
P paper_params() {
  P p = default_amlfc_params<double>();
  p.law = AdaptLaw::paper;
  return p;
}

P robust_params() {
  P p = default_amlfc_params<double>();
  p.law = AdaptLaw::robust;
  p.robust = {0, 0, 0, 0, 0, 0, 0.005}; // every option off: each test turns on the one it checks
  return p;
}

TEST(RobustLaw, LeakageAloneDecaysAMeanExponentiallyTowardItsInitialValueAtRateSigma) {
  P p = robust_params();
  p.robust.sigma_per_s = 2.0;
  S st = initial_state(p);
  const double m0 = p.initial.e.mean[1];
  st.sys.e.mean[1] = m0 - 1.0;                       // NS of E moved 1 deg out, still within the invariants
  const int n = 200;                                 // 1 s at 5 ms
  for (int k = 0; k < n; ++k) step(p, st, 0.0, 0.0); // e = 0: no gradient step (eq. 14's bound is 0)
  const double off = st.sys.e.mean[1] - m0;
  EXPECT_NEAR(off, -std::pow(1.0 - 2.0 * 0.005, n), 1e-12); // the discrete leakage, exactly
  // exp(-sigma t), within the discretisation's n (sigma Ts)^2 / 2 = 1 % and a half
  EXPECT_NEAR(off, -std::exp(-2.0 * 1.0), 0.015 * std::exp(-2.0));
  EXPECT_EQ(st.sys.e.mean[0], p.initial.e.mean[0]); // the others were at their initial values
}

TEST(RobustLaw, EModificationLeaksInProportionToThePropagationError) {
  P p = robust_params();
  p.robust.emod_per_deg_s = 3.0;
  p.robust.dead_zone_deg = 10.0; // no gradient step: the leakage alone
  S st = initial_state(p);
  const double v0 = p.initial.de.width[2];
  st.sys.de.width[2] = v0 + 4.0;
  const int n = 100;
  for (int k = 0; k < n; ++k) step(p, st, 0.5, 0.0); // p_e = 0.5 deg
  EXPECT_NEAR(st.sys.de.width[2] - v0, 4.0 * std::pow(1.0 - 3.0 * 0.5 * 0.005, n), 1e-12);
  S idle = initial_state(p);
  idle.sys.de.width[2] = v0 + 4.0;
  for (int k = 0; k < n; ++k) step(p, idle, 0.0, 0.0); // p_e = 0: no leakage
  EXPECT_EQ(idle.sys.de.width[2], v0 + 4.0);
}

TEST(RobustLaw, TheDeadZoneStopsAdaptationBelowTheThreshold) {
  P p = robust_params();
  p.robust.dead_zone_deg = 0.5;
  P paper = paper_params();
  for (double e : {0.3, -0.45, 0.49}) {
    S st = initial_state(p), sp = initial_state(paper);
    AmlfcTelemetry<double, 5, 5> tel;
    step(p, st, e, 0.0, &tel);
    step(paper, sp, e, 0.0);
    EXPECT_TRUE(st.sys == p.initial) << e;      // nothing moved
    EXPECT_FALSE(sp.sys == paper.initial) << e; // where the paper law adapts
    EXPECT_FALSE(tel.applied);
    EXPECT_EQ(tel.beta_m, 0.0);
  }
  S st = initial_state(p);
  step(p, st, 0.8, 0.0); // above the threshold it adapts
  EXPECT_FALSE(st.sys == p.initial);
}

TEST(RobustLaw, TheNormalisedStepIsThePaperStepDividedByOnePlusNTimesTheGradientNorm) {
  P p = robust_params();
  p.robust.normalise = 0.7;
  P paper = paper_params();
  S st = initial_state(p), sp = initial_state(paper);
  const auto inf = evaluate(p.initial, 0.8, 3.0);
  const auto g = gradient(p.initial, inf);
  const double n = 1.0 + 0.7 * (g.norm2_mean() + g.norm2_width());
  step(p, st, 0.8, 3.0);
  step(paper, sp, 0.8, 3.0);
  for (std::size_t k = 0; k < 5; ++k) {
    const double dm = sp.sys.e.mean[k] - p.initial.e.mean[k];
    EXPECT_NEAR(st.sys.e.mean[k] - p.initial.e.mean[k], dm / n, 1e-12 + 1e-9 * std::abs(dm)) << k;
  }
  EXPECT_GT(std::abs(sp.sys.e.mean[2] - p.initial.e.mean[2]), 1e-6); // the step is not empty
}

TEST(RobustLaw, AtAShorterPeriodTheStepShrinksByTsOverTheRatePeriod) {
  P p = robust_params();
  p.robust.rate_period_s = 0.005;
  p.robust.ts_s = 0.001; // 1 kHz: a fifth of the step, five times as many steps
  P paper = paper_params();
  S st = initial_state(p), sp = initial_state(paper);
  step(p, st, 0.8, 3.0);
  step(paper, sp, 0.8, 3.0);
  for (std::size_t k = 0; k < 5; ++k) {
    const double dm = sp.sys.de.mean[k] - p.initial.de.mean[k];
    EXPECT_NEAR(st.sys.de.mean[k] - p.initial.de.mean[k], dm / 5, 1e-12 + 1e-9 * std::abs(dm)) << k;
  }
  S same = initial_state(p);
  p.robust.ts_s = 0.005; // at the rate period itself: the paper's step
  step(p, same, 0.8, 3.0);
  EXPECT_TRUE(same.sys == sp.sys);
}

/// Central difference of U in one input at the origin.
double fd_slope(const FuzzySystem<double, 5, 5>& s, bool of_e) {
  const double h = 1e-5;
  const double up = of_e ? evaluate(s, h, 0.0).u : evaluate(s, 0.0, h).u;
  const double dn = of_e ? evaluate(s, -h, 0.0).u : evaluate(s, 0.0, -h).u;
  return (up - dn) / (2 * h);
}

/// Inputs that make the paper law steepen U at the origin: a slow sweep of e with de following it.
template <typename Fn> void drive(Fn&& f, int n) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.3);
  for (int k = 0; k < n; ++k) {
    const double t = k * 0.005;
    f(1.5 * std::sin(2.0 * t) + noise(rng), 3.0 * std::cos(2.0 * t) + 4.0 * noise(rng));
  }
}

TEST(RobustLaw, TheSlopeBoundHoldsAfterManyStepsByFiniteDifferencesOfU) {
  P p = robust_params();
  p.robust.slope_max = 1.1;
  P paper = paper_params();
  S st = initial_state(p), sp = initial_state(paper);
  drive(
      [&](double e, double de) {
        step(p, st, e, de);
        step(paper, sp, e, de);
      },
      20000);
  const double s0e = fd_slope(p.initial, true), s0d = fd_slope(p.initial, false);
  EXPECT_NEAR(st.slope0.e, s0e, 1e-6 * std::abs(s0e)); // the analytic slope of the initial system
  EXPECT_NEAR(st.slope0.de, s0d, 1e-6 * std::abs(s0d));
  const double pe = fd_slope(sp.sys, true) / s0e, pd = fd_slope(sp.sys, false) / s0d;
  EXPECT_GT(std::max(std::abs(pe), std::abs(pd)), 1.1); // unbounded, the law steepens U
  EXPECT_LE(std::abs(fd_slope(st.sys, true)), 1.1 * std::abs(s0e) * (1 + 1e-6));
  EXPECT_LE(std::abs(fd_slope(st.sys, false)), 1.1 * std::abs(s0d) * (1 + 1e-6));
  EXPECT_FALSE(st.sys == p.initial); // it adapted, within the bound
}

TEST(RobustLaw, WithEveryOptionOffItIsThePaperLawBitForBit) {
  P p = robust_params();
  P paper = paper_params();
  S st = initial_state(p), sp = initial_state(paper);
  bool same = true;
  drive(
      [&](double e, double de) {
        const auto a = step(p, st, e, de), b = step(paper, sp, e, de);
        same = same && std::memcmp(&a.u, &b.u, sizeof a.u) == 0 &&
               std::memcmp(&st.sys, &sp.sys, sizeof st.sys) == 0 && st.beta_m == sp.beta_m;
      },
      5000);
  EXPECT_TRUE(same);
  EXPECT_FALSE(sp.sys == paper.initial);
}

TEST(RobustLaw, ThePaperLawIgnoresTheRobustOptions) {
  P a = paper_params();
  P b = a;
  b.robust = {5.0, 5.0, 0.3, 2.0, 1.1, 0.01, 0.001};
  S sa = initial_state(a), sb = initial_state(b);
  bool same = true;
  drive(
      [&](double e, double de) {
        const auto x = step(a, sa, e, de), y = step(b, sb, e, de);
        same = same && std::memcmp(&x.u, &y.u, sizeof x.u) == 0 &&
               std::memcmp(&sa.sys, &sb.sys, sizeof sa.sys) == 0;
      },
      5000);
  EXPECT_TRUE(same);
}

TEST(RobustLaw, Eq14AndTheJointBoundHoldAtEveryAppliedUpdate) {
  P p = robust_params();
  p.robust = {0.5, 1.0, 0.05, 0.1, 0.0, 0.005, 0.001};
  S st = initial_state(p);
  int applied = 0;
  bool ok = true;
  drive(
      [&](double e, double de) {
        AmlfcTelemetry<double, 5, 5> tel;
        step(p, st, e, de, &tel);
        if (tel.beta_m > 0 || tel.beta_v > 0) {
          ++applied;
          ok = ok && tel.beta_m / tel.bound_m + tel.beta_v / tel.bound_v < 1.0;
        }
      },
      20000);
  EXPECT_TRUE(ok);
  EXPECT_GT(applied, 1000);
}

TEST(RobustLaw, OptionsOutsideTheirRangesAreRefused) {
  P p = robust_params();
  EXPECT_TRUE(valid_params(p));
  for (auto bad : {&RobustLawParams<double>::sigma_per_s, &RobustLawParams<double>::emod_per_deg_s,
                   &RobustLawParams<double>::dead_zone_deg, &RobustLawParams<double>::normalise,
                   &RobustLawParams<double>::slope_max, &RobustLawParams<double>::rate_period_s}) {
    P q = p;
    q.robust.*bad = -1.0;
    EXPECT_FALSE(valid_params(q));
    q.robust.*bad = std::nan("");
    EXPECT_FALSE(valid_params(q));
    P paper = q;
    paper.law = AdaptLaw::paper; // unused options are not checked
    EXPECT_TRUE(valid_params(paper));
  }
  P q = p;
  q.law = static_cast<AdaptLaw>(2);
  EXPECT_FALSE(valid_params(q));
}

} // namespace
} // namespace amlfc::core
