// SPDX-License-Identifier: Apache-2.0
#pragma once
/// AMLFC's robust adaptive law (docs/CONTROLLER.md#the-robust-law): the paper's gradient step of
/// eq. 12-13 with the modifications of robust adaptive control that keep an adaptation from
/// drifting under a steady error, each an option that is off at 0: sigma-modification (leakage
/// toward the initial sets), e-modification (leakage in proportion to |p_e|), a normalised gradient,
/// a true dead zone on the adaptation and a bound on the controller's slope at the origin.

#include <cstdint>

#include "amlfc/core/fuzzy_system.hpp"

namespace amlfc::core {

/// Which adaptive law moves the sets (docs/CONTROLLER.md#the-robust-law).
enum class AdaptLaw : std::uint8_t {
  paper = 0,  // eq. 12-13 as the rate rule gives them: today's behaviour, bit for bit
  robust = 1, // eq. 12-13 with the modifications of RobustLawParams
};

/// The modifications of AdaptLaw::robust. Each is off at 0; ranges are those of the scenario keys.
/// The defaults (sigma 0.2/s, rate period 5 ms, the rest off) are the measured choice of
/// docs/CONTROLLER.md#the-ride-targets (tests/tools/ride_targets.py); the paper law ignores them.
template <typename T> struct RobustLawParams {
  T sigma_per_s = T(0.2);     // [1/s] leakage toward the initial sets, [0, 100]: bounds the drift
                              // a steady error drives (sigma-modification)
  T emod_per_deg_s = T(0);    // [1/(deg s)] leakage sigma_e |p_e|, [0, 100]: acts only while the
                              // error that drives the drift is there (e-modification)
  T dead_zone_deg = T(0);     // [deg] no gradient step while |p_e| is below, [0, 10]: noise does not
                              // adapt the sets (Algorithm 5's adj only freezes the rates)
  T normalise = T(0);         // [-] the step is divided by 1 + normalise (|Q_m|^2 + |Q_v|^2), [0, 1e6]
  T slope_max = T(0);         // [-] |dU/de| and |dU/dde| at the origin stay within this multiple of
                              // the initial system's, [0, 100]; 0 off. Keeps the loop's gain margin
  T rate_period_s = T(0.005); // [s] the rates are per step of this period, [0, 1]; 0 off. At a shorter
                              // period the step shrinks by Ts / this, so the sets move as fast per
                              // second as at this period, not faster with every extra step
  T ts_s = T(0.005);          // [s] control period: the leakage is per second (set by the chain)
  friend constexpr bool operator==(const RobustLawParams&, const RobustLawParams&) = default;
};

/// A build may leave the robust law out (AMLFC_WITHOUT_ROBUST_LAW; the firmware compiles it, the
/// link carries its options, docs/FIRMWARE.md): AdaptLaw::robust is then invalid, and the paper
/// law's step is the one compiled.
#if defined(AMLFC_WITHOUT_ROBUST_LAW)
inline constexpr bool kHasRobustLaw = false;
#else
inline constexpr bool kHasRobustLaw = true;
#endif

/// A build may leave the slope bound out (it costs one more inference a step): the firmware
/// defines AMLFC_WITHOUT_SLOPE_BOUND for its 5,000-instruction step; slope_max > 0 is then invalid.
#if defined(AMLFC_WITHOUT_SLOPE_BOUND)
inline constexpr bool kHasSlopeBound = false;
#else
inline constexpr bool kHasSlopeBound = true;
#endif

template <typename T> inline bool valid_params(const RobustLawParams<T>& r) {
  auto in = [](T x, T lo, T hi) { return std::isfinite(x) && x >= lo && x <= hi; };
  return in(r.sigma_per_s, T(0), T(100)) && in(r.emod_per_deg_s, T(0), T(100)) &&
         in(r.dead_zone_deg, T(0), T(10)) && in(r.normalise, T(0), T(1e6)) && in(r.slope_max, T(0), T(100)) &&
         in(r.rate_period_s, T(0), T(1)) && (kHasSlopeBound || r.slope_max == T(0)) &&
         std::isfinite(r.ts_s) && r.ts_s > T(0) && r.ts_s <= T(1);
}

/// dU/de [1/deg] and dU/dde [1/(deg/s)] at e = de = 0. U depends on an input only through x - m
/// of that input's sets, so dU/dx = -sum_a dU/dm_a: the mean gradient of eq. 10 gives the slope.
template <typename T> struct OriginSlope {
  T e = T(0);
  T de = T(0);
};

template <typename T, std::size_t NE, std::size_t NDE>
inline OriginSlope<T> origin_slope(const FuzzySystem<T, NE, NDE>& s, Path path) {
  const auto inf = evaluate(s, T(0), T(0), path);
  const auto g = gradient(s, inf);
  OriginSlope<T> out;
  for (std::size_t k = 0; k < NE; ++k) out.e -= g.e.mean[k];
  for (std::size_t k = 0; k < NDE; ++k) out.de -= g.de.mean[k];
  return out;
}

namespace detail {

/// x <- x - lambda (x - x0) for every mean and width: leakage toward the initial sets.
template <typename T, std::size_t N>
inline void leak(GaussianBank<T, N>& x, const GaussianBank<T, N>& x0, T lambda) {
  for (std::size_t k = 0; k < N; ++k) {
    x.mean[k] -= lambda * (x.mean[k] - x0.mean[k]);
    x.width[k] -= lambda * (x.width[k] - x0.width[k]);
  }
}

template <typename T> constexpr T abs_of(T x) { return x < T(0) ? -x : x; }

/// Whether a slope is within `k` times the initial one (in magnitude).
template <typename T> inline bool within_slope(const OriginSlope<T>& s, const OriginSlope<T>& s0, T k) {
  return abs_of(s.e) <= k * abs_of(s0.e) && abs_of(s.de) <= k * abs_of(s0.de);
}

} // namespace detail
} // namespace amlfc::core
