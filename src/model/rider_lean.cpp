// SPDX-License-Identifier: Apache-2.0
// The rider's speed control by lean (docs/RIDING.md).
#include "model/rider_lean.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>

namespace amlfc::model {

namespace {
constexpr double kDegToRad = std::numbers::pi / 180;
constexpr double kKmhToMps = 1 / 3.6;
} // namespace

namespace {
/// steady_lean_rad() given atan2(a, g) and hypot(g, a).
double steady_lean_from(const LeanPlant& plant, double a, double road_moment_nm, double atan_rad,
                        double hypot_mps2) {
  // m l (g sin psi - a cos psi) = m l sqrt(g^2 + a^2) sin(psi - atan(a/g)).
  const double rhs = a * plant.inertia_kgm - road_moment_nm;
  const double arg = std::clamp(rhs / (plant.ml_kgm * hypot_mps2), -1.0, 1.0);
  return atan_rad + std::asin(arg);
}
} // namespace

double steady_lean_rad(const LeanPlant& plant, double accel_mps2, double road_moment_nm) {
  const double g = plant.gravity_mps2;
  const double a = accel_mps2;
  return steady_lean_from(plant, a, road_moment_nm, std::atan2(a, g), std::hypot(g, a));
}

double RiderLean::steady_lean(double accel_mps2, double road_moment_nm) {
  // Keyed on the bits of a_d: -0 and +0 have different atan2.
  const auto bits = std::bit_cast<std::uint64_t>(accel_mps2);
  if (!lean_cached_ || bits != lean_a_bits_) {
    lean_cached_ = true;
    lean_a_bits_ = bits;
    lean_atan_rad_ = std::atan2(accel_mps2, plant_.gravity_mps2);
    lean_hypot_mps2_ = std::hypot(plant_.gravity_mps2, accel_mps2);
  }
  return steady_lean_from(plant_, accel_mps2, road_moment_nm, lean_atan_rad_, lean_hypot_mps2_);
}

void RiderLean::delay_push(double t_s, double psi_rad) {
  if (delay_size_ == delay_.size()) {
    // Full: unroll the ring into one twice as long, oldest first.
    std::vector<std::pair<double, double>> grown(std::max<std::size_t>(16, 2 * delay_.size()));
    for (std::size_t k = 0; k < delay_size_; ++k) grown[k] = delay_[(delay_head_ + k) % delay_.size()];
    delay_ = std::move(grown);
    delay_head_ = 0;
  }
  delay_[(delay_head_ + delay_size_) % delay_.size()] = {t_s, psi_rad};
  ++delay_size_;
}

RiderLean::RiderLean(const RiderLeanParams& p, const LeanPlant& plant) : p_(p), plant_(plant) { reset(); }

void RiderLean::reset(double lean_rad) {
  t_s_ = 0;
  lean_rad_ = lean_rad;
  rate_rps_ = 0;
  delayed_rad_ = lean_rad;
  cap_mps_ = std::numeric_limits<double>::infinity();
  delay_head_ = 0;
  delay_size_ = 0;
}

Lean RiderLean::step(double dt_s, const RiderSense& sense) {
  Lean out;
  t_s_ += dt_s;
  // The target speed: the profile, capped for an obeying rider. The first pushback caps the target
  // at the speed the rider has then, and the cap falls while the pushback lasts: the rider stops
  // asking for more at once, however far the profile still is.
  if (p_.obeys_pushback && std::abs(sense.pushback_deg) > p_.pushback_obey_deg) {
    if (!std::isfinite(cap_mps_)) cap_mps_ = std::abs(sense.v_mps);
    cap_mps_ = std::max(0.0, cap_mps_ - p_.pushback_slowdown_kmh_per_s * kKmhToMps * dt_s);
  }
  // The rider aims at where the profile is going (preview_s ahead): the loop's lag is made up for.
  const double profile_mps = interpolate_linear(p_.speed_profile, t_s_ + p_.preview_s, 0) * kKmhToMps;
  const double v_target = std::copysign(std::min(std::abs(profile_mps), cap_mps_), profile_mps);
  out.v_target_mps = v_target;
  const double a_d = std::clamp(p_.k_v_per_s * (v_target - sense.v_mps), -p_.brake_mps2, p_.accel_mps2);
  out.lean_cmd_rad = steady_lean(a_d, sense.road_moment_nm);

  // Reaction time: the lean wanted at t - reaction_s is the one acted on at t.
  delay_push(t_s_, out.lean_cmd_rad);
  const double due_s = t_s_ - p_.reaction_s + 1e-9 * dt_s; // a hair of slack for rounding in t
  while (delay_size_ > 0 && delay_[delay_head_].first <= due_s) {
    delayed_rad_ = delay_[delay_head_].second;
    delay_head_ = (delay_head_ + 1) % delay_.size();
    --delay_size_;
  }
  const double bound = p_.lean_max_deg * kDegToRad;
  const double wanted = std::clamp(delayed_rad_, -bound, bound);
  // phi'' = omega^2 (wanted - phi) - 2 omega phi', critically damped (omega = 1/tau), solved exactly
  // over the step with the wanted lean held: with e = phi - wanted and b = phi' + omega e,
  // e(t) = (e + b t) exp(-omega t) and phi'(t) = (phi' - omega b t) exp(-omega t).
  if (!lag_cached_ || std::bit_cast<std::uint64_t>(dt_s) != lag_dt_bits_) {
    lag_cached_ = true;
    lag_dt_bits_ = std::bit_cast<std::uint64_t>(dt_s);
    lag_factor_ = std::exp(-dt_s / p_.lean_tau_s);
  }
  const double omega = 1 / p_.lean_tau_s;
  const double e0 = lean_rad_ - wanted;
  const double b = rate_rps_ + omega * e0;
  double rate = (rate_rps_ - omega * b * dt_s) * lag_factor_;
  double next = wanted + (e0 + b * dt_s) * lag_factor_;
  // A body's lean rate cannot jump: beyond the acceleration bound it changes at the bound over the
  // step, and it never exceeds the rate bound (the lean then moves by the trapezoid of the rates).
  const double max_dv = p_.lean_accel_max_dps2 * kDegToRad * dt_s;
  const double rate_max = p_.lean_rate_max_dps * kDegToRad;
  if (std::abs(rate - rate_rps_) > max_dv || std::abs(rate) > rate_max) {
    rate = std::clamp(std::clamp(rate, rate_rps_ - max_dv, rate_rps_ + max_dv), -rate_max, rate_max);
    next = lean_rad_ + 0.5 * (rate_rps_ + rate) * dt_s;
  }
  if (std::abs(next) > bound) { // an overshoot under the bounds stops at the lean bound
    next = std::copysign(bound, next);
    rate = 0;
  }
  out.lean_rate_rps = (next - lean_rad_) / dt_s;
  rate_rps_ = rate;
  lean_rad_ = next;
  out.lean_rad = next;
  return out;
}

} // namespace amlfc::model
