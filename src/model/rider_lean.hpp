// SPDX-License-Identifier: Apache-2.0
#pragma once
/// The rider as a human speed controller (docs/RIDING.md). The rider leans by phi relative to the
/// platform; the combined pendulum's COM angle is psi = theta + phi, where theta is the platform pitch
/// the sensors measure. With the controller holding theta near its reference, the lean sets psi and
/// with it the acceleration. The lean is kinematic: the reaction of the rider's own rotation on the
/// vehicle is neglected, only the COM angle matters.
///
/// Each step: v_target from the speed profile preview_s ahead (capped for an obeying rider under
/// pushback), a_d = clamp(k_v (v_target - v), -a_brake, a_accel), the lean psi_d that gives a_d
/// against the road and air (steady_lean_rad), delayed by the reaction time, bounded to
/// +-lean_max, and followed by a critically damped second-order lean (time constant lean_tau_s)
/// whose acceleration and rate are bounded: the lean rate, which the gyro sees, never jumps.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "model/params.hpp"
#include "model/road.hpp"

namespace amlfc::model {

struct RiderLeanParams {                   // [rider], beside the sway keys
  double k_v_per_s = 0.8;                  // a_d per m/s of speed error
  double accel_mps2 = 0.9;                 // a_accel: the hardest the rider asks to accelerate
  double brake_mps2 = 1.5;                 // a_brake: the hardest the rider asks to brake
  double reaction_s = 0.2;                 // delay between wanting a lean and having it
  double preview_s = 1.2;                  // the rider aims at the profile's speed this far ahead
  double lean_tau_s = 0.15;                // 1/omega_n of the critically damped lean
  double lean_rate_max_dps = 15;           // |phi'| bound
  double lean_accel_max_dps2 = 60;         // |phi''| bound
  double lean_max_deg = 20;                // |phi| bound
  double pushback_obey_deg = 1;            // an obeying rider slows while |pushback offset| exceeds this
  double pushback_slowdown_kmh_per_s = 2;  // ... by this much per second
  bool obeys_pushback = true;              // false: the rider ignores the nose-up warning
  std::vector<ProfilePoint> speed_profile; // (t s, km/h), piecewise linear; empty: no lean at all
};

inline constexpr std::array<Field<RiderLeanParams>, 11> kRiderLeanFields{{
    {"k_v_per_s", &RiderLeanParams::k_v_per_s, 0, 10, "1/s", "speed gain of the rider k_v"},
    // Riders' logs launch at 0.77-0.79 m/s^2 from 2 to 10 km/h (speed averaged over 1 s) and stay
    // within +-0.9 m/s^2 (5th-95th percentile) while riding (docs/LOGS.md, "The rider"): 0.9 asked
    // launches the twin so. Up to 5 (0.5 g) is what a standing rider can hold on a single wheel.
    {"accel_mps2", &RiderLeanParams::accel_mps2, 0, 5, "m/s^2", "largest acceleration asked, a_accel"},
    // Above the logs' -0.9 m/s^2 (5th percentile), so that a stop can be firmer than the riding.
    {"brake_mps2", &RiderLeanParams::brake_mps2, 0, 5, "m/s^2", "largest deceleration asked, a_brake"},
    // Human reaction 0.1-1 s; 0 for an ideal rider.
    {"reaction_s", &RiderLeanParams::reaction_s, 0, 2, "s", "reaction delay of the lean"},
    // A rider knows the speed they are heading for: aiming that far ahead on the profile makes up for
    // the lean's and the balance loop's lag (1.2 s on the euc preset), so that the twin follows a log's
    // speed swings as closely as the rider who made them (docs/LOGS.md, "The rider"). 0: no preview.
    {"preview_s", &RiderLeanParams::preview_s, 0, 5, "s",
     "how far ahead on the speed profile the rider aims"},
    // A body does not jump to a lean, nor does its lean rate jump: it settles over a few tenths of
    // a second (critically damped, 63 % of a step after 2.15 tau, 0.32 s at the default).
    {"lean_tau_s", &RiderLeanParams::lean_tau_s, 0.02, 5, "s", "time constant 1/omega_n of the lean"},
    {"lean_rate_max_dps", &RiderLeanParams::lean_rate_max_dps, 0.1, 200, "deg/s", "bound on |phi'|"},
    // A standing rider shifts the hips with some hundred deg/s^2 at most; 60 reaches the rate bound
    // in a quarter of a second.
    {"lean_accel_max_dps2", &RiderLeanParams::lean_accel_max_dps2, 1, 5000, "deg/s^2", "bound on |phi''|"},
    {"lean_max_deg", &RiderLeanParams::lean_max_deg, 0, 45, "deg", "bound on |phi|"},
    {"pushback_obey_deg", &RiderLeanParams::pushback_obey_deg, 0, 15, "deg",
     "pushback offset an obeying rider reacts to"},
    {"pushback_slowdown_kmh_per_s", &RiderLeanParams::pushback_slowdown_kmh_per_s, 0, 50, "km/h/s",
     "how fast an obeying rider lowers the target speed"},
}};
inline std::span<const Field<RiderLeanParams>> rider_lean_fields() { return kRiderLeanFields; }

/// What the rider's sense of the vehicle needs: the steady relation between the COM angle psi and the
/// acceleration a of the wheeled pendulum with psi'' = 0, psi' = 0:
///   m l (g sin psi - a cos psi) = a (r M_a - J_r / r) - M_road,
/// with M_a = M_w + m + (J_w + J_r)/r^2 (the mass matrix's y entry) and M_road the moment of the road
/// and air forces about the contact patch (plant.hpp road_moment_nm; > 0 pitches forward).
struct LeanPlant {
  double ml_kgm = 0;      // m l of the combined pendulum
  double inertia_kgm = 0; // r M_a - J_r / r
  double gravity_mps2 = 9.81;
};

/// The COM angle psi that holds acceleration a against a road moment (closed form of the relation
/// above): psi = atan(a/g) + asin((a inertia - M_road) / (m l sqrt(g^2 + a^2))), the asin argument
/// clamped to [-1, 1]. With no wheel inertia and no road it is atan(a/g): a = g tan psi.
double steady_lean_rad(const LeanPlant& plant, double accel_mps2, double road_moment_nm);

/// What the rider senses this step.
struct RiderSense {
  double v_mps = 0;          // the vehicle's speed
  double pushback_deg = 0;   // the supervisor's pushback offset on theta_ref (signed; the size counts)
  double road_moment_nm = 0; // the road and air moment about the contact patch (for the trim)
};

/// The lean for the coming step.
struct Lean {
  double lean_rad = 0;      // phi at the end of the step
  double lean_rate_rps = 0; // mean phi' over the step (held over it): the plant's input
  double v_target_mps = 0;  // what the rider aims for now
  double lean_cmd_rad = 0;  // psi_d before delay, bounds and rate limit
};

class RiderLean {
public:
  RiderLean(const RiderLeanParams& p, const LeanPlant& plant);
  /// t = 0, lean `lean_rad`, empty delay line (it outputs the initial lean until it fills), no
  /// speed cap.
  void reset(double lean_rad = 0);
  /// Advances dt seconds: call before the plant step over the same dt.
  Lean step(double dt_s, const RiderSense& sense);
  double lean_rad() const { return lean_rad_; }
  /// phi' at the end of the last step (the filter's state; Lean::lean_rate_rps is the step's mean).
  double lean_rate_rps() const { return rate_rps_; }
  double time_s() const { return t_s_; }
  /// The obeying rider's cap on |v_target| since the first pushback, m/s (infinity before it; it
  /// falls while a pushback lasts and never rises again).
  double speed_cap_mps() const { return cap_mps_; }

private:
  RiderLeanParams p_;
  LeanPlant plant_;
  double t_s_ = 0;
  double lean_rad_ = 0;
  double rate_rps_ = 0; // phi' now
  double delayed_rad_ = 0;
  double cap_mps_ = 0; // set by reset()
  // (time, psi_d) awaiting the reaction time: a ring of delay_size_ entries from delay_head_,
  // grown by doubling (it holds about reaction_s / dt entries).
  std::vector<std::pair<double, double>> delay_;
  std::size_t delay_head_ = 0, delay_size_ = 0;
  // What depends only on dt (the filter's exp(-dt/tau)) and on a_d (steady_lean_rad's atan2 and hypot), kept
  // for the next step: the rider's dt never changes and a_d repeats while it is clamped.
  std::uint64_t lag_dt_bits_ = 0;
  double lag_factor_ = 0;
  bool lag_cached_ = false;
  std::uint64_t lean_a_bits_ = 0;
  double lean_atan_rad_ = 0, lean_hypot_mps2_ = 0;
  bool lean_cached_ = false;
  double steady_lean(double accel_mps2, double road_moment_nm);
  void delay_push(double t_s, double psi_rad);
};

} // namespace amlfc::model
