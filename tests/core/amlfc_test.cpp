// SPDX-License-Identifier: Apache-2.0
#include "amlfc/core/amlfc.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace amlfc::core {
namespace {

using Params = AmlfcParams<double>;
using State = AmlfcState<double>;
using Tel = AmlfcTelemetry<double, 5, 5>;

/// The paper's law (eq. 12-13, Theorem 1's rates): what these tests check. The default law is the
/// robust one (robust_law_test.cpp); Amlfc.TheDefaultLawIsTheRobustOne says so.
Params paper_params() {
  Params p = default_amlfc_params<double>();
  p.law = AdaptLaw::paper;
  return p;
}

TEST(Amlfc, TheDefaultLawIsTheRobustOne) {
  const Params p = default_amlfc_params<double>();
  EXPECT_EQ(p.law, AdaptLaw::robust);
  EXPECT_EQ(p.robust.sigma_per_s, 0.2);
  EXPECT_EQ(p.robust.rate_period_s, 0.005);
  EXPECT_TRUE(valid_params(p));
}

bool invariants_hold(const Params& p, const State& st) {
  return satisfies(st.sys.e, p.e_bounds) && satisfies(st.sys.de, p.de_bounds) &&
         validate(st.sys) == Status::ok && std::isfinite(st.beta_m) && std::isfinite(st.beta_v);
}

TEST(Amlfc, DefaultParamsAreValidAndStartAtThePaperRates) {
  const auto p = paper_params();
  ASSERT_TRUE(valid_params(p));
  const auto st = initial_state(p);
  EXPECT_EQ(st.beta_m, 0.02);
  EXPECT_EQ(st.beta_v, 0.02);
  EXPECT_EQ(p.adj_deg, 0.1);
  auto bad = p;
  bad.eta_m = 2.0; // Theorem 1 needs eta < 2
  EXPECT_FALSE(valid_params(bad));
  bad = p;
  bad.e_bounds.min_gap = 6.0; // four gaps of 6 do not fit in [-10, 10]
  EXPECT_FALSE(valid_params(bad));
}

TEST(Amlfc, AnEtaWhoseHalfUnderflowsIsRefused) {
  // Found by fuzz/controller_fuzz.cpp (corpus entry regress-amlfc-eta-underflow): at p_e = 0 the
  // bound of eq. 14 is +inf, and with eta = the smallest subnormal eta / 2 rounds to 0, so the
  // rate became 0 x inf = NaN.
  auto p = paper_params();
  p.eta_m = std::numeric_limits<double>::denorm_min();
  EXPECT_FALSE(valid_params(p));
  p.eta_m = 1.0;
  p.eta_v = std::numeric_limits<double>::denorm_min();
  EXPECT_FALSE(valid_params(p));
  p.eta_v = 2 * std::numeric_limits<double>::denorm_min(); // tiny, but half of it is not 0
  ASSERT_TRUE(valid_params(p));
  auto st = initial_state(p);
  step(p, st, 0.0, 0.0);
  EXPECT_TRUE(std::isfinite(st.beta_v));
}

TEST(Amlfc, OutputIsTheFixedControllersBeforeAnyAdaptation) {
  const auto p = paper_params();
  auto st = initial_state(p);
  FuzzyState fs;
  const auto fixed = step(default_fuzzy_params<double>(), fs, 1.7, -3.0);
  EXPECT_EQ(step(p, st, 1.7, -3.0).u, fixed.u);
}

/// Bounds so wide that the projection never acts: for comparing raw updates with the paper.
Params unbounded(Params p) {
  p.e_bounds = {1e-9, -1e6, 1e6, 1e-9, 1e6};
  p.de_bounds = {1e-9, -1e6, 1e6, 1e-9, 1e6};
  p.beta_max = 1e12;
  return p;
}

TEST(Amlfc, UpdateIsEq12And13WithTheorem1Rates) {
  auto p = unbounded(paper_params());
  p.eta_m = 0.3;
  p.eta_v = 0.7;
  auto st = initial_state(p);
  const double e = 0.8, de = 3.0;
  const auto before = st.sys;
  Tel tel;
  step(p, st, e, de, &tel);
  ASSERT_TRUE(tel.applied);
  ASSERT_FALSE(tel.projected);
  // Recompute everything from the definitions.
  const auto inf = evaluate(before, e, de);
  const auto g = gradient(before, inf);
  const double pe = e + p.tau_p_s * de; // eq. 9
  EXPECT_DOUBLE_EQ(tel.p_e, pe);
  const double ratio2 = (pe / e) * (pe / e);
  const double beta_m = p.eta_m / (g.norm2_mean() * ratio2); // eq. 14 with eta
  const double beta_v = p.eta_v / (g.norm2_width() * ratio2);
  EXPECT_NEAR(tel.beta_m, beta_m, 1e-12 * beta_m);
  EXPECT_NEAR(tel.beta_v, beta_v, 1e-12 * beta_v);
  EXPECT_NEAR(tel.bound_m, 2 / (g.norm2_mean() * ratio2), 1e-12 * tel.bound_m);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_NEAR(st.sys.e.mean[k], before.e.mean[k] + beta_m * pe * g.e.mean[k], 1e-12);       // eq. 12
    EXPECT_NEAR(st.sys.de.width[k], before.de.width[k] + beta_v * pe * g.de.width[k], 1e-12); // eq. 13
  }
}

TEST(Amlfc, RatesAreCappedAtBetaMax) {
  auto p = paper_params();
  p.beta_max = 1.0;
  auto st = initial_state(p);
  Tel tel;
  step(p, st, 0.8, 3.0, &tel); // Theorem 1 asks for about 44 here
  EXPECT_TRUE(tel.rates_recomputed);
  EXPECT_EQ(st.beta_m, p.beta_max);
}

TEST(Amlfc, RatesAreKeptInsideTheAdjDeadZone) {
  const auto p = paper_params();
  auto st = initial_state(p);
  Tel tel;
  // |p_e| = |e + tau_p de| = 0.09 < adj = 0.1: Algorithm 5 does not recompute.
  const double e = 0.05, de = 0.04 / p.tau_p_s;
  step(p, st, e, de, &tel);
  EXPECT_NEAR(tel.p_e, 0.09, 1e-12);
  EXPECT_FALSE(tel.rates_recomputed);
  EXPECT_EQ(st.beta_m, 0.02);
  EXPECT_EQ(st.beta_v, 0.02);
  EXPECT_TRUE(tel.applied); // the parameters still learn, at the kept rates
  EXPECT_LE(tel.beta_m, 0.02);
}

TEST(Amlfc, AnUpdateMovesUTowardReducingTheError) {
  // Descent: with dU/ds . delta s = beta p_e ||Q||^2, U at the same input rises when p_e > 0.
  auto p = paper_params();
  p.eta_m = p.eta_v = 0.05; // small steps: the first-order prediction holds
  // Floors below the initial widths: the default floors sit at them, so every narrowing step
  // would be projected and the test would see only the widening ones.
  p.e_bounds.width_min = 0.25;
  p.de_bounds.width_min = 1;
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> e(-4.5, 4.5), de(-18, 18);
  int checked = 0;
  for (int k = 0; k < 2000; ++k) {
    auto st = initial_state(p);
    const double x = e(rng), y = de(rng);
    Tel tel;
    const double u0 = step(p, st, x, y, &tel).u;
    if (!tel.applied || tel.projected) continue;
    const double u1 = evaluate(st.sys, x, y).u;
    if (std::abs(tel.p_e) < 1e-6) continue;
    EXPECT_GT((u1 - u0) * tel.p_e, 0.0) << x << " " << y;
    ++checked;
  }
  EXPECT_GT(checked, 1000);
}

/// One random input: mostly ordinary, sometimes zero, huge, tiny, NaN or infinite.
double random_input(std::mt19937_64& rng, double scale) {
  std::uniform_int_distribution<int> kind(0, 19);
  std::normal_distribution<double> n(0.0, scale);
  switch (kind(rng)) {
  case 0: return 0.0;
  case 1: return 1e300 * (rng() % 2 ? 1 : -1);
  case 2: return 1e-300 * (rng() % 2 ? 1 : -1);
  case 3: return std::numeric_limits<double>::quiet_NaN();
  case 4: return std::numeric_limits<double>::infinity() * (rng() % 2 ? 1 : -1);
  case 5: return n(rng) * 100;
  default: return n(rng);
  }
}

void run_random_steps(const Params& p, int steps, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto st = initial_state(p);
  int applied = 0, invalid = 0;
  for (int k = 0; k < steps; ++k) {
    if (k % 100000 == 0) st = initial_state(p);
    const double e = random_input(rng, 3.0), de = random_input(rng, 12.0);
    Tel tel;
    const auto out = step(p, st, e, de, &tel);
    ASSERT_TRUE(std::isfinite(out.u));
    if (!out.valid()) {
      ASSERT_EQ(out.u, 0.0);
      ++invalid;
    } else {
      ASSERT_GE(out.u, -1.0);
      ASSERT_LE(out.u, 1.0);
    }
    ASSERT_TRUE(invariants_hold(p, st)) << "step " << k << " e " << e << " de " << de;
    if (tel.applied) {
      ++applied;
      if (!p.paper_literal) { // eq. 14 for each kind of parameter that moved
        ASSERT_GT(tel.beta_m + tel.beta_v, 0.0);
        ASSERT_GE(tel.beta_m, 0.0);
        ASSERT_GE(tel.beta_v, 0.0);
        if (tel.beta_m > 0) {
          ASSERT_LT(tel.beta_m, tel.bound_m) << "step " << k;
        }
        if (tel.beta_v > 0) {
          ASSERT_LT(tel.beta_v, tel.bound_v) << "step " << k;
        }
      }
    }
  }
  EXPECT_GT(applied, steps / 2);
  EXPECT_GT(invalid, 0);
}

TEST(Amlfc, InvariantsAndEq14HoldOverAMillionRandomSteps) { run_random_steps(paper_params(), 1000000, 41); }

TEST(Amlfc, InvariantsHoldOnTheActiveCellPathAndInLiteralMode) {
  auto p = paper_params();
  p.path = Path::active_cell;
  run_random_steps(p, 200000, 42);
  p.paper_literal = true;
  run_random_steps(p, 200000, 43);
}

TEST(Amlfc, NonFiniteInputGivesInvalidZeroAndLeavesTheParametersAlone) {
  const auto p = paper_params();
  auto st = initial_state(p);
  const auto before = st.sys;
  const auto out = step(p, st, std::numeric_limits<double>::quiet_NaN(), 1.0);
  EXPECT_EQ(out.status, Status::non_finite_input);
  EXPECT_EQ(out.u, 0.0);
  EXPECT_EQ(st.sys.e.mean, before.e.mean);
  EXPECT_EQ(st.sys.de.width, before.de.width);
}

TEST(Amlfc, ParameterFaultNbMeanAndWidthZeroIsAbsorbed) {
  // The parameter-uncertainty scenario: at 10 s the NB set of E and of DE get mean 0, width 0.
  const auto p = paper_params();
  auto st = initial_state(p);
  for (int k = 0; k < 100; ++k) step(p, st, 1.0, -2.0);
  st.sys.e.mean[0] = st.sys.e.width[0] = 0.0;
  st.sys.de.mean[0] = st.sys.de.width[0] = 0.0;
  Tel tel;
  const auto out = step(p, st, -1.0, 2.0, &tel);
  EXPECT_TRUE(tel.repaired);
  EXPECT_TRUE(out.valid());
  EXPECT_TRUE(std::isfinite(out.u));
  EXPECT_TRUE(invariants_hold(p, st));
  EXPECT_LT(st.sys.e.mean[0], st.sys.e.mean[1]);
  EXPECT_GE(st.sys.e.width[0], p.e_bounds.width_min);
  // NaN injected into a parameter goes back to its initial value.
  st.sys.de.width[2] = std::numeric_limits<double>::quiet_NaN();
  step(p, st, 0.5, 0.5, &tel);
  EXPECT_TRUE(tel.repaired);
  EXPECT_TRUE(invariants_hold(p, st));
}

TEST(Amlfc, AnInfiniteMeanIsRepairedAtTheNextStep) {
  // Found by fuzz/controller_fuzz.cpp (corpus entry regress-amlfc-infinite-mean, the last DE mean
  // set to -inf): an infinite mean was not seen as broken, and every step returned
  // non_finite_input from then on.
  const auto p = paper_params();
  for (const double bad : {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()})
    for (std::size_t k = 0; k < 5; ++k) {
      auto st = initial_state(p);
      st.sys.e.mean[k] = bad;
      Tel tel;
      const auto out = step(p, st, 0.0, 0.0, &tel);
      EXPECT_TRUE(tel.repaired) << "mean " << k << " = " << bad;
      EXPECT_TRUE(out.valid()) << "mean " << k << " = " << bad;
      EXPECT_TRUE(invariants_hold(p, st));
      EXPECT_EQ(st.sys.e.mean[k], p.initial.e.mean[k]); // back to its initial value
    }
}

TEST(Amlfc, ZeroErrorAppliesNoUpdate) {
  // e = 0 makes eq. 14's bound 0: no positive rate satisfies it, so nothing may change.
  const auto p = paper_params();
  auto st = initial_state(p);
  const auto before = st.sys;
  Tel tel;
  step(p, st, 0.0, 5.0, &tel);
  EXPECT_FALSE(tel.applied);
  EXPECT_EQ(st.sys.e.mean, before.e.mean);
}

/// Algorithms 4 and 5 transcribed as printed: unshifted exponentials, the four rules of the cell,
/// Algorithm 5 first (with the old rates inside dm and dsd), then Algorithm 4.
struct Literal {
  std::array<double, 5> m, sd, mde, sdde;
  double beta_m, beta_v;
};

void literal_reference(Literal& L, const Grid<double, 5, 5>& t, double E, double DE, double adj,
                       double beta_max) {
  E = std::min(std::max(E, L.m[0]), L.m[4]);
  DE = std::min(std::max(DE, L.mde[0]), L.mde[4]);
  int x = 0, y = 0;
  while (x < 3 && E > L.m[x + 1]) ++x;
  while (y < 3 && DE > L.mde[y + 1]) ++y;
  const double m1 = L.m[x], m2 = L.m[x + 1], m6 = L.mde[y], m7 = L.mde[y + 1];
  const double sd1 = L.sd[x], sd2 = L.sd[x + 1], sd6 = L.sdde[y], sd7 = L.sdde[y + 1];
  const double e1 = std::exp(-std::pow(E - m1, 2) / std::pow(sd1, 2));
  const double e2 = std::exp(-std::pow(m2 - E, 2) / std::pow(sd2, 2));
  const double de1 = std::exp(-std::pow(DE - m6, 2) / std::pow(sd6, 2));
  const double de2 = std::exp(-std::pow(m7 - DE, 2) / std::pow(sd7, 2));
  const double S = e1 * de1 + e1 * de2 + e2 * de1 + e2 * de2;
  const double U =
      (e1 * de1 * t[x][y] + e1 * de2 * t[x][y + 1] + e2 * de1 * t[x + 1][y] + e2 * de2 * t[x + 1][y + 1]) / S;
  const double pe = E + DE;
  // Algorithm 5.
  if (std::abs(pe) >= adj && E != 0) {
    const double bm = L.beta_m, bv = L.beta_v;
    const double a1 = bm * 2 * (t[x][y] - U) * (e1 * de1) * ((E - m1) / std::pow(sd1, 2)) / S;
    const double a2 = bm * 2 * (t[x + 1][y] - U) * (e2 * de1) * ((E - m2) / std::pow(sd2, 2)) / S;
    const double a6 = bm * 2 * (t[x][y] - U) * (e1 * de1) * ((DE - m6) / std::pow(sd6, 2)) / S;
    const double a7 = bm * 2 * (t[x][y + 1] - U) * (e1 * de2) * ((DE - m7) / std::pow(sd7, 2)) / S;
    const double s1 = bv * ((E - m1) / sd1) * a1 / bm, s2 = bv * ((E - m2) / sd2) * a2 / bm;
    const double s6 = bv * ((DE - m6) / sd6) * a6 / bm, s7 = bv * ((DE - m7) / sd7) * a7 / bm;
    const double k = std::pow(1 + DE / E, 2);
    L.beta_m = std::min(1 / (k * (a1 * a1 + a2 * a2 + a6 * a6 + a7 * a7)), beta_max);
    L.beta_v = std::min(0.002 / (k * (s1 * s1 + s2 * s2 + s6 * s6 + s7 * s7)), beta_max);
  }
  // Algorithm 4.
  const double bm = L.beta_m, bv = L.beta_v;
  const double dm1 = bm * pe * 2 * (t[x][y] - U) * (e1 * de1) * ((E - m1) / std::pow(sd1, 2)) / S;
  const double dm2 = bm * pe * 2 * (t[x + 1][y] - U) * (e2 * de1) * ((E - m2) / std::pow(sd2, 2)) / S;
  const double dm6 = bm * pe * 2 * (t[x][y] - U) * (e1 * de1) * ((DE - m6) / std::pow(sd6, 2)) / S;
  const double dm7 = bm * pe * 2 * (t[x][y + 1] - U) * (e1 * de2) * ((DE - m7) / std::pow(sd7, 2)) / S;
  const double dvd1 = bv * pe * ((E - m1) / sd1) * dm1 / bm, dvd2 = bv * pe * ((E - m2) / sd2) * dm2 / bm;
  const double dvd6 = bv * pe * ((DE - m6) / sd6) * dm6 / bm, dvd7 = bv * pe * ((DE - m7) / sd7) * dm7 / bm;
  L.m[x] += dm1;
  L.m[x + 1] += dm2;
  L.mde[y] += dm6;
  L.mde[y + 1] += dm7;
  L.sd[x] += dvd1;
  L.sd[x + 1] += dvd2;
  L.sdde[y] += dvd6;
  L.sdde[y + 1] += dvd7;
}

TEST(Amlfc, LiteralModeFollowsAlgorithms4And5AsPrinted) {
  auto p = unbounded(paper_params());
  p.paper_literal = true;
  // Algorithm 5 divides by the old rate squared (its dm carry beta_m): from the paper's 0.02 the
  // first recomputed rate is ~2500 / ||q||^2 and the means cross, which the projection then
  // repairs. From 1 the printed updates stay small enough to compare unprojected.
  p.beta_init = 1.0;
  std::mt19937_64 rng(51);
  std::uniform_real_distribution<double> e(-4, 4), de(-15, 15);
  int compared = 0;
  for (int trial = 0; trial < 500; ++trial) {
    auto st = initial_state(p);
    Literal L{st.sys.e.mean, st.sys.e.width, st.sys.de.mean, st.sys.de.width, st.beta_m, st.beta_v};
    const double x = e(rng), y = de(rng);
    Tel tel;
    step(p, st, x, y, &tel);
    literal_reference(L, st.sys.out, x, y, p.adj_deg, p.beta_max);
    if (tel.projected || !tel.applied) continue; // the invariants are ours, not the paper's
    ++compared;
    EXPECT_NEAR(st.beta_m, L.beta_m, 1e-9 * L.beta_m);
    EXPECT_NEAR(st.beta_v, L.beta_v, 1e-9 * L.beta_v);
    for (std::size_t k = 0; k < 5; ++k) {
      EXPECT_NEAR(st.sys.e.mean[k], L.m[k], 1e-9 * (1 + std::abs(L.m[k])));
      EXPECT_NEAR(st.sys.e.width[k], L.sd[k], 1e-9 * (1 + std::abs(L.sd[k])));
      EXPECT_NEAR(st.sys.de.mean[k], L.mde[k], 1e-9 * (1 + std::abs(L.mde[k])));
      EXPECT_NEAR(st.sys.de.width[k], L.sdde[k], 1e-9 * (1 + std::abs(L.sdde[k])));
    }
  }
  EXPECT_GT(compared, 100);
}

} // namespace
} // namespace amlfc::core
