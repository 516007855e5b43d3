// SPDX-License-Identifier: Apache-2.0
#pragma once
/// The adaptive Mamdani-like fuzzy controller (AMLFC, paper section III.B-C, eq. 7-22,
/// Algorithms 4-5): the fuzzy system of fuzzy_system.hpp whose means and widths follow the
/// gradient of 1/2 e^2 online, with learning rates under Theorem 1's bound: the paper's bound with a
/// cap (the default), the plant-normalised bound of plant_gain.hpp, or the paper's rate uncapped.

#include <cstdint>

#include "amlfc/core/control.hpp"
#include "amlfc/core/plant_gain.hpp"
#include "amlfc/core/projection.hpp"
#include "amlfc/core/robust_law.hpp"

namespace amlfc::core {

/// Which bound sets the learning rates (docs/CONTROLLER.md#learning-rates-three-rules).
enum class RateRule : std::uint8_t {
  capped = 0, // min(eta/2 x eq. 14's bound, beta_max): in most steps the cap, a fixed rate
  plant = 1,  // min(eta/2 x the plant-normalised bound, beta_max), with the plant gain estimated online
  paper = 2,  // eta/2 x eq. 14's bound, no cap: the paper's adopted rate as printed
};

/// What limited the means' rate in one step (the widths' follow the same rule).
enum class RateLimit : std::uint8_t {
  none = 0,      // no adaptation this step (invalid input)
  dead_zone = 1, // |p_e| < adj: the kept rate, at most eta/2 x this step's bound
  cap = 2,       // beta_max was below eta/2 x the bound
  bound = 3,     // eta/2 x the bound
};

template <typename T, std::size_t NE = 5, std::size_t NDE = 5> struct AmlfcParams {
  FuzzySystem<T, NE, NDE> initial{}; // starting sets and rule table; also the repair values
  Path path = Path::full_grid;       // which U is adapted (the gradient is exact for that path)
  T tau_p_s = T(0.1);                // [s] p_e = e + tau_p * de (eq. 9); the paper's literal form is 1 s.
                                     // Longer over-weights the filtered gyro (docs/CONTROLLER.md)
  T eta_m = T(1);                    // [-] Theorem 1 numerator for the means, (0, 2); paper 1
  T eta_v = T(0.5);                  // [-] the same for the widths, (0, 2), eta_m + eta_v < 2 (joint
                                     // bound): the two ratios then sum to at most 0.75 (docs/CONTROLLER.md)
  T beta_init = T(0.02);             // [-] initial beta_m and beta_v (paper section IV)
  T beta_max = T(0.2);               // [-] cap on a rate, > 0: fast adaptation that stays quiet and
                                     // keeps float with double (docs/CONTROLLER.md)
  T adj_deg = T(0.1);                // [deg] rates are not recomputed while |p_e| < adj (Algorithm 5)
  SetBounds<T> e_bounds{};           // [deg] invariants of the E sets
  SetBounds<T> de_bounds{};          // [deg/s] invariants of the DE sets
  bool paper_literal = false;        // Algorithms 4-5 as printed (see step_literal)
  RateRule rate = RateRule::capped;  // which bound sets the rates
  PlantGainParams<T> plant{};        // the plant-gain estimate of RateRule::plant
  // The sets' law (robust_law.hpp): the robust one where the build has it. The paper's stays
  // selectable and drifts into a limit cycle under steady load (docs/CONTROLLER.md).
  AdaptLaw law = kHasRobustLaw ? AdaptLaw::robust : AdaptLaw::paper;
  RobustLawParams<T> robust{}; // the modifications of AdaptLaw::robust
  friend constexpr bool operator==(const AmlfcParams&, const AmlfcParams&) = default;
};

/// The defaults of docs/CONTROLLER.md on the default system. Bounds: neighbouring means at least
/// 0.2 x the initial spacing apart, the outer means within 2 x their initial value, widths in
/// [0.6, 4] x the initial spacing: a set may widen but never narrow below its initial width, since
/// a narrower ZO set of E makes U a steep switch around e = 0 (docs/CONTROLLER.md).
template <typename T> constexpr AmlfcParams<T> default_amlfc_params() {
  AmlfcParams<T> p{};
  p.initial = default_system<T>();
  p.e_bounds = {T(0.5), T(-10), T(10), T(1.5), T(10)};
  p.de_bounds = {T(2), T(-40), T(40), T(6), T(40)};
  return p;
}

/// Everything that changes while the controller runs.
template <typename T, std::size_t NE = 5, std::size_t NDE = 5> struct AmlfcState {
  FuzzySystem<T, NE, NDE> sys{}; // current means and widths (rule table fixed)
  T beta_m = T(0);               // learning rate of the means, as last recomputed
  T beta_v = T(0);               // learning rate of the widths
  PlantGainState<T> plant{};     // RateRule::plant's estimate of the plant gain
  OriginSlope<T> slope0{};       // the initial system's slope at the origin (the slope bound)
};

template <typename T, std::size_t NE, std::size_t NDE>
inline AmlfcState<T, NE, NDE> initial_state(const AmlfcParams<T, NE, NDE>& p) {
  AmlfcState<T, NE, NDE> s{p.initial, p.beta_init, p.beta_init, initial_state(p.plant)};
  if constexpr (kHasRobustLaw) {
    if (p.law == AdaptLaw::robust && p.robust.slope_max > T(0)) s.slope0 = origin_slope(p.initial, p.path);
  }
  return s;
}

/// What one step did, for logs and reports.
template <typename T, std::size_t NE, std::size_t NDE> struct AmlfcTelemetry {
  Inference<T, NE, NDE> inf{};       // U, clamped inputs, active cell, firing strengths
  T p_e = T(0);                      // [deg] propagation error (eq. 9)
  T beta_m = T(0);                   // rate applied to the means this step
  T beta_v = T(0);                   // rate applied to the widths this step
  T bound_m = T(0);                  // the rule's upper bound on beta_m this step (+inf: unbounded)
  T bound_v = T(0);                  // the rule's upper bound on beta_v
  T plant_accel_dps2 = T(0);         // [deg/s^2 per U] the plant-gain estimate (RateRule::plant)
  RateLimit limit = RateLimit::none; // what limited beta_m
  bool rates_recomputed = false;     // outside the adj dead zone
  bool applied = false;              // parameters changed by eq. 12-13
  bool projected = false;            // the invariants had to move a parameter after the update
  bool repaired = false;             // the parameters were invalid on entry (injected fault)
};

/// A build may leave Algorithms 4-5 as printed out (paper_literal, a reproduction of the paper's
/// text, not a mode to ride on): the firmware defines AMLFC_WITHOUT_PAPER_LITERAL for its 16 KB
/// flash budget. Such parameters are then invalid, so they are refused where they are checked.
#if defined(AMLFC_WITHOUT_PAPER_LITERAL)
inline constexpr bool kHasPaperLiteral = false;
#else
inline constexpr bool kHasPaperLiteral = true;
#endif
/// Likewise the rules other than capped (the estimator's least squares do not fit the budget):
/// the firmware defines AMLFC_CAPPED_RATE_ONLY.
#if defined(AMLFC_CAPPED_RATE_ONLY)
inline constexpr bool kHasRateRules = false;
#else
inline constexpr bool kHasRateRules = true;
#endif

/// Checks the parameters once (host: at load; target: at init). Returns false if unusable.
template <typename T, std::size_t NE, std::size_t NDE>
inline bool valid_params(const AmlfcParams<T, NE, NDE>& p) {
  if (p.paper_literal && !kHasPaperLiteral) return false;
  if (p.rate != RateRule::capped && (!kHasRateRules || p.rate > RateRule::paper || !valid_params(p.plant)))
    return false;
  if (p.law != AdaptLaw::paper && (!kHasRobustLaw || p.law != AdaptLaw::robust || !valid_params(p.robust)))
    return false;
  auto in_open = [](T x, T lo, T hi) { return std::isfinite(x) && x > lo && x < hi; };
  // eta / 2 multiplies eq. 14's bound, +inf at p_e = 0: a half that underflows to 0 would give NaN.
  if (!(p.eta_m * T(0.5) > T(0)) || !(p.eta_v * T(0.5) > T(0))) return false;
  // Means and widths move in the same step: eq. 21 with both gives beta_m/bound_m + beta_v/bound_v < 1,
  // and each ratio can reach eta/2, so the etas must share the 2 (docs/CONTROLLER.md).
  if (!(p.eta_m + p.eta_v < T(2))) return false;
  return validate(p.initial) == Status::ok && std::isfinite(p.tau_p_s) && p.tau_p_s >= T(0) &&
         in_open(p.eta_m, T(0), T(2)) && in_open(p.eta_v, T(0), T(2)) && std::isfinite(p.beta_init) &&
         p.beta_init > T(0) && std::isfinite(p.beta_max) && p.beta_max >= p.beta_init &&
         std::isfinite(p.adj_deg) && p.adj_deg >= T(0) && feasible(p.e_bounds, NE) &&
         feasible(p.de_bounds, NDE) && satisfies(p.initial.e, p.e_bounds) &&
         satisfies(p.initial.de, p.de_bounds);
}

namespace detail {

template <typename T> constexpr T min_of(T a, T b) { return b < a ? b : a; }

/// m += beta_m p_e dU/dm, v += beta_v p_e dU/dv (eq. 12-13) into `next`; false if non-finite.
template <typename T, std::size_t N>
inline bool add_step(GaussianBank<T, N>& next, const GaussianBank<T, N>& g, T km, T kv) {
  // x - x is 0 for a finite x and NaN for an infinite or NaN one, so the sum of them is 0 exactly
  // when every new value is finite: two instructions a value where isfinite takes five.
  T probe = T(0);
  for (std::size_t k = 0; k < N; ++k) {
    next.mean[k] += km * g.mean[k];
    next.width[k] += kv * g.width[k];
    probe += (next.mean[k] - next.mean[k]) + (next.width[k] - next.width[k]);
  }
  return probe == T(0);
}

/// Returns a set to its initial mean and width when its width is not a width of these bounds (0,
/// negative or non-finite) or its mean is not finite: such a set says nothing about where it
/// belongs, and projecting it instead would pool it with its healthy neighbours. The
/// parameter-uncertainty fault puts NB at mean 0, width 0: projected, NB and NS of E were pooled
/// at -1.45 and -0.95, next to ZO, and U became a steep switch near e = 0 (docs/CONTROLLER.md).
template <typename T, std::size_t N>
inline void restore_broken_sets(GaussianBank<T, N>& g, const GaussianBank<T, N>& nominal,
                                const SetBounds<T>& b) {
  for (std::size_t k = 0; k < N; ++k)
    if (!(g.width[k] >= b.width_min) || !std::isfinite(g.width[k]) || !std::isfinite(g.mean[k])) {
      g.mean[k] = nominal.mean[k];
      g.width[k] = nominal.width[k];
    }
}

/// Repairs parameters that were broken from outside (the parameter-uncertainty scenario sets a
/// mean and a width to 0): broken sets go back to their initial values, then the invariants are
/// restored by projection.
template <typename T, std::size_t NE, std::size_t NDE>
inline bool repair(const AmlfcParams<T, NE, NDE>& p, FuzzySystem<T, NE, NDE>& s) {
  if (satisfies(s.e, p.e_bounds) && satisfies(s.de, p.de_bounds)) return false;
  restore_broken_sets(s.e, p.initial.e, p.e_bounds);
  restore_broken_sets(s.de, p.initial.de, p.de_bounds);
  project(s.e, p.e_bounds);
  project(s.de, p.de_bounds);
  return true;
}

/// Keeps the new parameters if finite, projected onto the invariants.
template <typename T, std::size_t NE, std::size_t NDE>
inline void commit(const AmlfcParams<T, NE, NDE>& p, AmlfcState<T, NE, NDE>& st, GaussianBank<T, NE>& next_e,
                   GaussianBank<T, NDE>& next_de, bool finite, AmlfcTelemetry<T, NE, NDE>& tel) {
  if (!finite) return; // a non-finite step is dropped whole: the old parameters stay
  tel.projected = project(next_e, p.e_bounds) | project(next_de, p.de_bounds);
  st.sys.e = next_e; // only the sets adapt: the rule table is not copied
  st.sys.de = next_de;
  tel.applied = true;
}

/// Algorithms 4-5 exactly as printed, for reproduction studies. Active cell only; each
/// parameter's change comes from one rule (dm1 from t[x][y], dm2 from t[x+1][y], dm6 from
/// t[x][y], dm7 from t[x][y+1]); p_e = E + DE; beta_m = 1 / ((1 + DE/E)^2 sum dm^2) and
/// beta_v = 0.002 / ((1 + DE/E)^2 sum dsd^2) with Algorithm 5's dm (old beta_m, no p_e) and dsd.
/// Algorithm 4's dvd = beta_v p_e ((E - m)/sd) dm / beta_m carries p_e twice (p_e^2 in all);
/// the literal mode keeps that. It keeps the guards too: a rate is not recomputed at E = 0, is
/// capped at beta_max, a non-finite update is dropped, and the invariants are projected.
template <typename T, std::size_t NE, std::size_t NDE>
inline void step_literal(const AmlfcParams<T, NE, NDE>& p, AmlfcState<T, NE, NDE>& st, T e_in, T de_in,
                         AmlfcTelemetry<T, NE, NDE>& tel) {
  const auto& s = st.sys;
  const auto& inf = tel.inf;
  const std::size_t x = inf.row, y = inf.col;
  const T pe = e_in + de_in;
  tel.p_e = pe;
  const T u = inf.u;
  // Algorithm 4's parts without beta and p_e; phi already divides by the sum of the four.
  const T d1 = e_in - s.e.mean[x], d2 = e_in - s.e.mean[x + 1];
  const T d6 = de_in - s.de.mean[y], d7 = de_in - s.de.mean[y + 1];
  const T v1 = s.e.width[x], v2 = s.e.width[x + 1], v6 = s.de.width[y], v7 = s.de.width[y + 1];
  const T q1 = T(2) * (s.out[x][y] - u) * inf.phi[x][y] * d1 / (v1 * v1);
  const T q2 = T(2) * (s.out[x + 1][y] - u) * inf.phi[x + 1][y] * d2 / (v2 * v2);
  const T q6 = T(2) * (s.out[x][y] - u) * inf.phi[x][y] * d6 / (v6 * v6);
  const T q7 = T(2) * (s.out[x][y + 1] - u) * inf.phi[x][y + 1] * d7 / (v7 * v7);
  const T r1 = d1 / v1 * q1, r2 = d2 / v2 * q2, r6 = d6 / v6 * q6, r7 = d7 / v7 * q7;
  // Algorithm 5, when |E + DE| >= adj.
  if ((pe < T(0) ? -pe : pe) >= p.adj_deg && e_in != T(0)) {
    const T k = (T(1) + de_in / e_in) * (T(1) + de_in / e_in);
    const T bm = st.beta_m, bv = st.beta_v;
    const T sm = bm * bm * (q1 * q1 + q2 * q2 + q6 * q6 + q7 * q7);
    const T sv = bv * bv * (r1 * r1 + r2 * r2 + r6 * r6 + r7 * r7);
    st.beta_m = k * sm > T(0) ? min_of(T(1) / (k * sm), p.beta_max) : p.beta_max;
    st.beta_v = k * sv > T(0) ? min_of(T(0.002) / (k * sv), p.beta_max) : p.beta_max;
    if (!std::isfinite(st.beta_m)) st.beta_m = p.beta_max;
    if (!std::isfinite(st.beta_v)) st.beta_v = p.beta_max;
    tel.rates_recomputed = true;
  }
  tel.beta_m = st.beta_m;
  tel.beta_v = st.beta_v;
  tel.bound_m = tel.bound_v = std::numeric_limits<T>::infinity(); // not enforced as printed
  auto next_e = s.e;
  auto next_de = s.de;
  const T km = st.beta_m * pe, kv = st.beta_v * pe * pe;
  next_e.mean[x] += km * q1;
  next_e.mean[x + 1] += km * q2;
  next_de.mean[y] += km * q6;
  next_de.mean[y + 1] += km * q7;
  next_e.width[x] += kv * r1;
  next_e.width[x + 1] += kv * r2;
  next_de.width[y] += kv * r6;
  next_de.width[y + 1] += kv * r7;
  const bool finite = std::isfinite(next_e.mean[x]) && std::isfinite(next_e.mean[x + 1]) &&
                      std::isfinite(next_de.mean[y]) && std::isfinite(next_de.mean[y + 1]) &&
                      std::isfinite(next_e.width[x]) && std::isfinite(next_e.width[x + 1]) &&
                      std::isfinite(next_de.width[y]) && std::isfinite(next_de.width[y + 1]);
  commit(p, st, next_e, next_de, finite && pe != T(0), tel);
}

/// The bound of one kind of parameter this step, +inf where it does not bound (q2 p_e^2 = 0).
/// capped, paper: Theorem 1 (eq. 14), 2 / (||Q_s||^2 (p_e/e)^2), written 2 e^2 / (||Q_s||^2 p_e^2) so
/// that e -> 0 gives a bound -> 0, not a NaN. plant: eq. 19-22 with p_e in e_m's place and the
/// estimated plant in place of eq. 20's unit Jacobian, p_e(N+1) = p_e (1 - g beta ||Q_s||^2), so
/// 2 / (g ||Q_s||^2); g [deg per U] = plant_gain().
template <typename T> struct RateBound {
  T e2, pe2, g;
  bool plant;
  T operator()(T q2) const {
    const T den = plant ? g * q2 : q2 * pe2;
    const T num = plant ? T(2) : T(2) * e2;
    return den > T(0) ? num / den : std::numeric_limits<T>::infinity();
  }
};

/// g [deg per U]: how much p_e = e + tau_p de moves per unit of U held over the horizon h, with b
/// the estimated angular acceleration per U: b (h^2 / 2 + tau_p h). The adapted parameters stay
/// changed, so their change of U acts over a horizon, not one step; h = tau_p (horizon_s = 0, at
/// least Ts) is the theorem's own look-ahead, a longer one counts the updates that follow.
template <typename T, std::size_t NE, std::size_t NDE>
inline T plant_gain(const AmlfcParams<T, NE, NDE>& p, T accel_dps2) {
  const T h0 = p.plant.horizon_s > T(0) ? p.plant.horizon_s : p.tau_p_s;
  const T h = h0 > p.plant.ts_s ? h0 : p.plant.ts_s;
  return accel_dps2 * (T(0.5) * h * h + p.tau_p_s * h);
}

/// AdaptLaw::robust's step from the applied rates (docs/CONTROLLER.md#the-robust-law): the gradient
/// step of eq. 12-13, normalised, dropped inside the dead zone or where it would steepen U at the
/// origin past the bound, then the leakage toward the initial sets. Every modification only
/// shrinks the gradient step, so eq. 14 and the joint bound hold wherever the paper law's do.
template <typename T, std::size_t NE, std::size_t NDE>
inline void adapt_robust(const AmlfcParams<T, NE, NDE>& p, AmlfcState<T, NE, NDE>& st,
                         AmlfcTelemetry<T, NE, NDE>& tel, const Gradient<T, NE, NDE>& grad, T pe) {
  const RobustLawParams<T>& r = p.robust;
  const T ape = abs_of(pe);
  T n = T(1) + r.normalise * (grad.norm2_mean() + grad.norm2_width());
  if (r.ts_s < r.rate_period_s) n *= r.rate_period_s / r.ts_s; // per second, not per step
  if (ape < r.dead_zone_deg || pe == T(0)) {
    tel.beta_m = tel.beta_v = T(0);
  } else {
    tel.beta_m /= n;
    tel.beta_v /= n;
  }
  auto next_e = st.sys.e;
  auto next_de = st.sys.de;
  bool finite = true;
  if (tel.beta_m > T(0) || tel.beta_v > T(0)) {
    finite = add_step(next_e, grad.e, tel.beta_m * pe, tel.beta_v * pe) &
             add_step(next_de, grad.de, tel.beta_m * pe, tel.beta_v * pe);
    if constexpr (kHasSlopeBound) {
      if (finite && r.slope_max > T(0)) {
        FuzzySystem<T, NE, NDE> cand = st.sys;
        cand.e = next_e;
        cand.de = next_de;
        project(cand.e, p.e_bounds); // as commit will: the projection may steepen U too
        project(cand.de, p.de_bounds);
        if (!within_slope(origin_slope(cand, p.path), st.slope0, r.slope_max)) {
          next_e = st.sys.e; // the step would steepen U past the bound: dropped, the leakage stays
          next_de = st.sys.de;
          tel.beta_m = tel.beta_v = T(0);
        }
      }
    }
  }
  const T lambda = min_of(r.ts_s * (r.sigma_per_s + r.emod_per_deg_s * ape), T(1));
  if (lambda > T(0)) {
    leak(next_e, p.initial.e, lambda);
    leak(next_de, p.initial.de, lambda);
  }
  if (lambda > T(0) || tel.beta_m > T(0) || tel.beta_v > T(0)) commit(p, st, next_e, next_de, finite, tel);
}

/// The adaptation of step(), after the inference that `tel` holds; fills the rest of `tel`.
/// e_raw, de_raw: the unclamped errors, which the plant-gain estimate regresses.
template <typename T, std::size_t NE, std::size_t NDE>
inline ControlOutput<T> adapt(const AmlfcParams<T, NE, NDE>& p, AmlfcState<T, NE, NDE>& st,
                              AmlfcTelemetry<T, NE, NDE>& tel, T e_raw, T de_raw) {
  tel.beta_m = st.beta_m;
  tel.beta_v = st.beta_v;
  if (!tel.inf.valid()) return {T(0), tel.inf.status};
  const ControlOutput<T> out{tel.inf.u, Status::ok};
  // The adaptation sees the clamped inputs: they are what U was computed from.
  const T e = tel.inf.e_in, de = tel.inf.de_in;
  if constexpr (kHasPaperLiteral) {
    if (p.paper_literal) {
      detail::step_literal(p, st, e, de, tel);
      return out;
    }
  }
  bool plant = false;
  T g = T(0);
  if constexpr (kHasRateRules) {
    if (p.rate == RateRule::plant) { // the estimate costs a 3 x 3 update: only where it is used
      update(p.plant, st.plant, e_raw, de_raw, tel.inf.u);
      tel.plant_accel_dps2 = plant_accel(p.plant, st.plant);
      plant = true;
      g = plant_gain(p, tel.plant_accel_dps2);
    }
  }
  const auto grad = gradient(st.sys, tel.inf);
  const T pe = e + p.tau_p_s * de; // eq. 9
  tel.p_e = pe;
  const RateBound<T> bound{e * e, pe * pe, g, plant};
  tel.bound_m = bound(grad.norm2_mean());
  tel.bound_v = bound(grad.norm2_width());
  // The paper takes beta = 1 / (...), i.e. eta = 1: half the bound.
  const T target_m = p.eta_m * T(0.5) * tel.bound_m, target_v = p.eta_v * T(0.5) * tel.bound_v;
  bool uncapped = false;
  if constexpr (kHasRateRules) uncapped = p.rate == RateRule::paper;
  const T cap = uncapped ? std::numeric_limits<T>::max() : p.beta_max;
  tel.limit = RateLimit::dead_zone;
  if ((pe < T(0) ? -pe : pe) >= p.adj_deg) { // Algorithm 5's dead zone
    tel.limit = cap < target_m ? RateLimit::cap : RateLimit::bound;
    st.beta_m = detail::min_of(target_m, cap);
    st.beta_v = detail::min_of(target_v, cap);
    tel.rates_recomputed = true;
  }
  // Inside the dead zone the kept rate may exceed this step's bound; apply at most eta/2 of it so
  // that the bound holds at every applied update, and with eta_m + eta_v < 2 the joint one too.
  tel.beta_m = detail::min_of(st.beta_m, target_m);
  tel.beta_v = detail::min_of(st.beta_v, target_v);
  if constexpr (kHasRobustLaw) {
    if (p.law == AdaptLaw::robust) {
      adapt_robust(p, st, tel, grad, pe);
      return out;
    }
  }
  if (!(tel.beta_m > T(0) || tel.beta_v > T(0)) || pe == T(0)) return out;
  auto next_e = st.sys.e;
  auto next_de = st.sys.de;
  const bool finite = detail::add_step(next_e, grad.e, tel.beta_m * pe, tel.beta_v * pe) &
                      detail::add_step(next_de, grad.de, tel.beta_m * pe, tel.beta_v * pe);
  commit(p, st, next_e, next_de, finite, tel);
  return out;
}

} // namespace detail

/// One AMLFC step: U from e (deg) and de (deg/s), then one adaptation of the means and widths.
/// Precondition: valid_params(p). The returned U is computed with the parameters on entry; it is
/// 0 with status != ok for a non-finite input, and then nothing adapts.
template <typename T, std::size_t NE, std::size_t NDE>
inline ControlOutput<T> step(const AmlfcParams<T, NE, NDE>& p, AmlfcState<T, NE, NDE>& st, T e_deg, T de_dps,
                             AmlfcTelemetry<T, NE, NDE>* out_tel = nullptr) {
  // The telemetry is built in a local and copied out only when asked for: written through a
  // pointer that may be null, none of its stores could be dropped (docs/PERFORMANCE.md). The
  // inference is constructed in it, not assigned: no zeroed AmlfcTelemetry, no copy of phi.
  const bool repaired = detail::repair(p, st.sys);
  AmlfcTelemetry<T, NE, NDE> tel{
      .inf = evaluate(st.sys, e_deg, de_dps, p.paper_literal ? Path::active_cell : p.path)};
  tel.repaired = repaired;
  const ControlOutput<T> out = detail::adapt(p, st, tel, e_deg, de_dps);
  if (out_tel) *out_tel = tel;
  return out;
}

} // namespace amlfc::core
