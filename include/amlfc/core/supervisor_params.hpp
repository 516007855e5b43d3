#pragma once
/// The safety supervisor's vocabulary (docs/SUPERVISOR.md): its states, the reasons it reports and
/// its thresholds, each with unit, default and the range valid_params() accepts. Freestanding.

#include <cstdint>
#include <type_traits>

namespace amlfc::core {

enum class SafetyState : std::uint8_t {
  disabled = 0, // not armed; the monitors are reset
  ready,        // armed, motor off, waiting for the engage gate
  running,      // balancing: the controller's duty reaches the motor
  fault,        // motor off; `fault` says why
};

/// Why the supervisor is in FAULT (SupervisorOutput::fault), why READY does not engage
/// (SupervisorOutput::blocked), or what started a degraded mode (SupervisorOutput::mode_fault).
/// The priority order is the one step() tests them in (root causes before their consequences:
/// a late loop or a bad sensor makes the controller output and the pitch wrong too); the numbers
/// are the codes in the CSV and on the link, so new reasons go at the end.
enum class Fault : std::uint8_t {
  none = 0,
  bad_params,          // valid_params() false (checked every step)
  deadline_missed,     // dt_s non-finite, <= 0 or > max_dt_s, or the deadline_missed flag
  sensor_non_finite,   // theta or rate NaN or infinite
  sensor_out_of_range, // gyro at an ADC rail or |rate| > rate_range_dps, for range_hold_s
  sensor_stuck,        // a reading exactly unchanged for stuck_s
  sensor_disagree,     // inclinometer and integrated gyro apart by disagree_deg, for disagree_hold_s
  controller_invalid,  // the controller flagged its duty invalid, or it is not finite
  pitch_limit,         // |theta| > pitch_limit_deg (or the inclinometer at a rail) for pitch_hold_s
  rider_absent,        // no rider for rider_off_hold_s (or half the footpad, slowly, half_pad_hold_s)
  not_level,           // READY only: |theta| >= engage_pitch_deg
  quick_stop,          // nearly stopped and |theta| > quickstop_deg: the rider let it drop
  both_sensors_lost,   // a degraded mode lost its remaining sensor: nothing left to balance on
  dead_reckon_timeout, // the inclinometer-lost mode ran out of its dead_reckon_s before the stop
};

/// Why the nose is pushed up (SupervisorOutput::pushback_reason) or why the rider is warned
/// (SupervisorOutput::warning). The warning reports the first that holds, in this order.
enum class Reason : std::uint8_t {
  none = 0,
  stop,         // a degraded mode is bringing the vehicle to a stop
  duty,         // the duty (or, in a current drive, the duty the drive needs) near its limit
  speed,        // the speed near its limit
  low_voltage,  // the battery's filtered voltage per cell near its lower limit
  high_voltage, // near its upper limit (regeneration into a full pack)
  motor_temp,   // the motor winding near its temperature limit
};
/// The reasons a warning can have (all but none).
inline constexpr unsigned kWarningReasons = 6;
static_assert(static_cast<unsigned>(Reason::motor_temp) == kWarningReasons, "a new Reason goes before this");

/// How RUNNING balances. Every mode but normal stops the vehicle with the stop pushback and then
/// takes the motor away (docs/SUPERVISOR.md, "Degraded modes").
enum class Mode : std::uint8_t {
  normal = 0,
  gyro_lost, // the rate is estimated from the inclinometer
  tilt_lost, // the angle is the gyro integrated with its last bias estimate, for dead_reckon_s
  rider_off, // the rider left at speed: the vehicle slows to a stop alone
};

constexpr const char* to_string(SafetyState s) {
  switch (s) {
  case SafetyState::disabled: return "disabled";
  case SafetyState::ready: return "ready";
  case SafetyState::running: return "running";
  case SafetyState::fault: return "fault";
  }
  return "unknown";
}

constexpr const char* to_string(Fault f) {
  switch (f) {
  case Fault::none: return "none";
  case Fault::bad_params: return "bad parameters";
  case Fault::deadline_missed: return "missed control deadline";
  case Fault::sensor_non_finite: return "sensor reading not finite";
  case Fault::sensor_out_of_range: return "sensor reading out of range";
  case Fault::sensor_stuck: return "sensor reading stuck";
  case Fault::sensor_disagree: return "inclinometer and gyro disagree";
  case Fault::controller_invalid: return "controller output invalid";
  case Fault::pitch_limit: return "pitch past the limit";
  case Fault::rider_absent: return "rider absent";
  case Fault::not_level: return "not level";
  case Fault::quick_stop: return "quick stop";
  case Fault::both_sensors_lost: return "both sensors lost";
  case Fault::dead_reckon_timeout: return "dead reckoning timed out";
  }
  return "unknown";
}

constexpr const char* to_string(Reason r) {
  switch (r) {
  case Reason::none: return "none";
  case Reason::stop: return "stop";
  case Reason::duty: return "duty";
  case Reason::speed: return "speed";
  case Reason::low_voltage: return "low_voltage";
  case Reason::high_voltage: return "high_voltage";
  case Reason::motor_temp: return "motor_temp";
  }
  return "unknown";
}

constexpr const char* to_string(Mode m) {
  switch (m) {
  case Mode::normal: return "normal";
  case Mode::gyro_lost: return "gyro_lost";
  case Mode::tilt_lost: return "tilt_lost";
  case Mode::rider_off: return "rider_off";
  }
  return "unknown";
}

/// True for the faults that only `enable` = false clears; the ride-ending ones clear when the
/// rider is off.
constexpr bool latched(Fault f) {
  return f != Fault::none && f != Fault::pitch_limit && f != Fault::rider_absent && f != Fault::not_level &&
         f != Fault::quick_stop;
}

/// Every threshold, with unit, default and range. Hold times: a condition true in n consecutive
/// steps of dt has held n dt; it trips once n dt >= hold - dt/2 (to within half a period, so that
/// rounding in the running sum cannot add a step); hold 0 trips at once. Defaults: open
/// single-wheel firmware (the VESC balance packages) where it gives one (docs/SUPERVISOR.md says
/// where each comes from). New fields go at the end: for_each_param's order is the link's.
template <typename T> struct SupervisorParams {
  // Engage
  T engage_pitch_deg = T(4); // [deg] engage only with |theta| < this; (0, 30]. Open firmware: 4
  T soft_start_s = T(0.1);   // [s] after the engage the duty limit ramps linearly from 0 to max_duty
                             // over this; [0, 10], 0: no ramp. Short against the unstable pole
  T max_duty = T(1);         // [-] duty limit once the ramp is done; (0, 1]
  // Ride-ending faults (recoverable)
  T pitch_limit_deg = T(30);    // [deg] |theta| past this for pitch_hold_s; (engage_pitch_deg, 90]
  T pitch_hold_s = T(0.25);     // [s] [0, 5]. Open firmware: 250 ms
  T rider_off_hold_s = T(0.25); // [s] [0, 5]. Open firmware: 250 ms
  // Integrity faults (latched)
  T max_dt_s = T(0.0075);            // [s] a measured period above this is a missed deadline; [1e-4, 1]
  std::uint16_t adc_max_code = 4095; // [counts] top code of both converters; 0: no rail checks
  T rate_range_dps = T(300);         // [deg/s] |rate| above this is out of range; (0, 1e4]
  T range_hold_s = T(0.05);          // [s] [0, 5]
  T stuck_s = T(0.5);                // [s] a reading exactly unchanged this long is stuck; [0, 60], 0: off
  T comp_tau_s = T(1);               // [s] time constant of the complementary estimate; (0, 100]
  T disagree_deg = T(10);            // [deg] |inclinometer - estimate| above this disagrees; (0, 90]
  T disagree_hold_s = T(0.1);        // [s] [0, 5]
  // Duty pushback
  T pushback_duty = T(0.8);      // [-] |duty| above this raises the nose; (0, 1]. Open firmware: 0.8
  T pushback_deg = T(3);         // [deg] size of the offset; [0, 15], 0: no pushback
  T pushback_rate_dps = T(3);    // [deg/s] rate away from 0; (0, 100]. VESC tiltback_duty_speed 3
  T pushback_release_dps = T(1); // [deg/s] rate back toward 0, every pushback; (0, 100]. VESC 1
  // Warnings and the other pushbacks (docs/SUPERVISOR.md, "The pushback family")
  T warn_duty = T(0.75);       // [-] |duty| above this warns; (0, pushback_duty)
  T speed_kmh = T(40);         // [km/h] |speed| above this raises the nose; (0, 200]
  T warn_speed_kmh = T(37);    // [km/h] warns above this; (0, speed_kmh)
  T speed_deg = T(3);          // [deg] [0, 15], 0: no speed pushback
  T speed_rate_dps = T(1);     // [deg/s] (0, 100]
  T cells = T(20);             // [cells] in series, for the per-cell voltages; [1, 40]
  T hv_cell_v = T(4.3);        // [V] per cell above this raises the nose; (warn_hv_cell_v, 5]
  T warn_hv_cell_v = T(4.25);  // [V] (lv_cell_v, hv_cell_v)
  T hv_deg = T(3);             // [deg] [0, 15]
  T hv_rate_dps = T(1);        // [deg/s] (0, 100]
  T lv_cell_v = T(3.0);        // [V] filtered per-cell voltage below this raises the nose; [2, warn)
  T warn_lv_cell_v = T(3.1);   // [V] (lv_cell_v, warn_hv_cell_v)
  T lv_deg = T(3);             // [deg] [0, 15]
  T lv_rate_dps = T(1);        // [deg/s] (0, 100]
  T lv_filter_s = T(2);        // [s] low-pass of the voltage the low limits judge; [0, 60]: a sag
                               // under acceleration shorter than this does not trip them
  T lv_release_v = T(0.1);     // [V] per cell: the low-voltage pushback lets go only this far
                               // above lv_cell_v; [0, 1]. Its own sag cannot hold it on
  T temp_motor_c = T(85);      // [degC] winding above this raises the nose; (warn, 250]
  T warn_temp_motor_c = T(80); // [degC] (-50, temp_motor_c)
  T temp_deg = T(3);           // [deg] [0, 15]
  T temp_rate_dps = T(1);      // [deg/s] (0, 100]
  // Degraded modes and stops (docs/SUPERVISOR.md, "Degraded modes")
  T walk_kmh = T(5);                // [km/h] above this a sensor fault or a rider off degrades instead of
                                    // cutting the motor; [0, 50]
  T stop_deg = T(5);                // [deg] the stop pushback's largest size; (0, 15]
  T stop_gain_deg_per_kmh = T(0.5); // [deg per km/h] below stop_deg / gain it shrinks with the speed; (0, 10]
  T stop_rate_dps = T(3);           // [deg/s] (0, 100]
  T stop_done_kmh = T(1);           // [km/h] a stop is done below this, held stop_hold_s; (0, 10]
  T stop_hold_s = T(0.5);           // [s] [0, 5]
  T rate_track_s = T(0.003);        // [s] gyro lost: time constant of the rate tracker; [0.001, 1]
  T bias_tau_s = T(5);              // [s] time constant of the gyro bias estimate; [0.1, 1000]
  T dead_reckon_s = T(20);          // [s] inclinometer lost: longest ride on the integrated gyro; (0, 120]
  T half_pad_kmh = T(5);            // [km/h] half the footpad off is a rider absent only below this; [0, 50]
  T half_pad_hold_s = T(0.5);       // [s] [0, 5]
  T quickstop_kmh = T(1);           // [km/h] below this ... [0, 10], 0: no quick stop
  T quickstop_deg = T(25);          // [deg] ... |theta| above this stops at once; (0, 90]
  // The warning (the buzz): each reason sounds this long (to within half a step) after its cause
  // is gone, so a limit crossed and left many times a second gives one warning, not a rattle;
  // [0, 5], 0: as it is
  T warn_hold_s = T(0.5); // [s]
  friend constexpr bool operator==(const SupervisorParams&, const SupervisorParams&) = default;
};

/// Checked at every step, so it is kept cheap: with finite bounds the comparisons alone refuse a
/// NaN (every comparison with it is false) and an infinity. Besides each range, the thresholds must
/// be consistent: every warning before its pushback, the low-voltage limits below the high ones.
template <typename T> inline bool valid_params(const SupervisorParams<T>& p) {
  auto in = [](T x, T lo, T hi) { return x >= lo && x <= hi; };
  auto in_open_low = [](T x, T lo, T hi) { return x > lo && x <= hi; };
  auto rate = [&](T x) { return in_open_low(x, T(0), T(100)); };
  auto angle = [&](T x) { return in(x, T(0), T(15)); };
  return in_open_low(p.engage_pitch_deg, T(0), T(30)) && in(p.soft_start_s, T(0), T(10)) &&
         in_open_low(p.max_duty, T(0), T(1)) && in_open_low(p.pitch_limit_deg, p.engage_pitch_deg, T(90)) &&
         in(p.pitch_hold_s, T(0), T(5)) && in(p.rider_off_hold_s, T(0), T(5)) &&
         in(p.max_dt_s, T(1e-4), T(1)) && in_open_low(p.rate_range_dps, T(0), T(1e4)) &&
         in(p.range_hold_s, T(0), T(5)) && in(p.stuck_s, T(0), T(60)) &&
         in_open_low(p.comp_tau_s, T(0), T(100)) && in_open_low(p.disagree_deg, T(0), T(90)) &&
         in(p.disagree_hold_s, T(0), T(5)) && in_open_low(p.pushback_duty, T(0), T(1)) &&
         angle(p.pushback_deg) && rate(p.pushback_rate_dps) && rate(p.pushback_release_dps) &&
         p.warn_duty > T(0) && p.warn_duty < p.pushback_duty && in_open_low(p.speed_kmh, T(0), T(200)) &&
         p.warn_speed_kmh > T(0) && p.warn_speed_kmh < p.speed_kmh && angle(p.speed_deg) &&
         rate(p.speed_rate_dps) && in(p.cells, T(1), T(40)) && p.hv_cell_v <= T(5) &&
         p.warn_hv_cell_v < p.hv_cell_v && angle(p.hv_deg) && rate(p.hv_rate_dps) && p.lv_cell_v >= T(2) &&
         p.lv_cell_v < p.warn_lv_cell_v && p.warn_lv_cell_v < p.warn_hv_cell_v && angle(p.lv_deg) &&
         rate(p.lv_rate_dps) && in(p.lv_filter_s, T(0), T(60)) && in(p.lv_release_v, T(0), T(1)) &&
         p.temp_motor_c <= T(250) && p.warn_temp_motor_c > T(-50) && p.warn_temp_motor_c < p.temp_motor_c &&
         angle(p.temp_deg) && rate(p.temp_rate_dps) && in(p.walk_kmh, T(0), T(50)) &&
         in_open_low(p.stop_deg, T(0), T(15)) && in_open_low(p.stop_gain_deg_per_kmh, T(0), T(10)) &&
         rate(p.stop_rate_dps) && in_open_low(p.stop_done_kmh, T(0), T(10)) &&
         in(p.stop_hold_s, T(0), T(5)) && in(p.rate_track_s, T(0.001), T(1)) &&
         in(p.bias_tau_s, T(0.1), T(1000)) && in_open_low(p.dead_reckon_s, T(0), T(120)) &&
         in(p.half_pad_kmh, T(0), T(50)) && in(p.half_pad_hold_s, T(0), T(5)) &&
         in(p.quickstop_kmh, T(0), T(10)) && in_open_low(p.quickstop_deg, T(0), T(90)) &&
         in(p.warn_hold_s, T(0), T(5));
}

/// The first rule of valid_params() that `p` breaks, as the field and what it must be ("warn_duty <
/// pushback_duty"), or nullptr if it breaks none: what a refusal names (the host before it sends
/// the thresholds to a target). The same rules in the same order as valid_params(), which stays the
/// per-step check; tests/link/target_test.cpp holds the two against each other.
template <typename T> constexpr const char* invalid_reason(const SupervisorParams<T>& p) {
  auto in = [](T x, T lo, T hi) { return x >= lo && x <= hi; };
  auto in_open_low = [](T x, T lo, T hi) { return x > lo && x <= hi; };
  auto rate = [&](T x) { return in_open_low(x, T(0), T(100)); };
  auto angle = [&](T x) { return in(x, T(0), T(15)); };
  struct Rule {
    bool ok;
    const char* name;
  };
  const Rule rules[] = {
      {in_open_low(p.engage_pitch_deg, T(0), T(30)), "engage_pitch_deg in (0, 30]"},
      {in(p.soft_start_s, T(0), T(10)), "soft_start_s in [0, 10]"},
      {in_open_low(p.max_duty, T(0), T(1)), "max_duty in (0, 1]"},
      {in_open_low(p.pitch_limit_deg, p.engage_pitch_deg, T(90)),
       "pitch_limit_deg in (engage_pitch_deg, 90]"},
      {in(p.pitch_hold_s, T(0), T(5)), "pitch_hold_s in [0, 5]"},
      {in(p.rider_off_hold_s, T(0), T(5)), "rider_off_hold_s in [0, 5]"},
      {in(p.max_dt_s, T(1e-4), T(1)), "max_dt_s in [1e-4, 1]"},
      {in_open_low(p.rate_range_dps, T(0), T(1e4)), "rate_range_dps in (0, 1e4]"},
      {in(p.range_hold_s, T(0), T(5)), "range_hold_s in [0, 5]"},
      {in(p.stuck_s, T(0), T(60)), "stuck_s in [0, 60]"},
      {in_open_low(p.comp_tau_s, T(0), T(100)), "comp_tau_s in (0, 100]"},
      {in_open_low(p.disagree_deg, T(0), T(90)), "disagree_deg in (0, 90]"},
      {in(p.disagree_hold_s, T(0), T(5)), "disagree_hold_s in [0, 5]"},
      {in_open_low(p.pushback_duty, T(0), T(1)), "pushback_duty in (0, 1]"},
      {angle(p.pushback_deg), "pushback_deg in [0, 15]"},
      {rate(p.pushback_rate_dps), "pushback_rate_dps in (0, 100]"},
      {rate(p.pushback_release_dps), "pushback_release_dps in (0, 100]"},
      {p.warn_duty > T(0), "warn_duty > 0"},
      {p.warn_duty < p.pushback_duty, "warn_duty < pushback_duty"},
      {in_open_low(p.speed_kmh, T(0), T(200)), "speed_kmh in (0, 200]"},
      {p.warn_speed_kmh > T(0), "warn_speed_kmh > 0"},
      {p.warn_speed_kmh < p.speed_kmh, "warn_speed_kmh < speed_kmh"},
      {angle(p.speed_deg), "speed_deg in [0, 15]"},
      {rate(p.speed_rate_dps), "speed_rate_dps in (0, 100]"},
      {in(p.cells, T(1), T(40)), "cells in [1, 40]"},
      {p.hv_cell_v <= T(5), "hv_cell_v <= 5"},
      {p.warn_hv_cell_v < p.hv_cell_v, "warn_hv_cell_v < hv_cell_v"},
      {angle(p.hv_deg), "hv_deg in [0, 15]"},
      {rate(p.hv_rate_dps), "hv_rate_dps in (0, 100]"},
      {p.lv_cell_v >= T(2), "lv_cell_v >= 2"},
      {p.lv_cell_v < p.warn_lv_cell_v, "lv_cell_v < warn_lv_cell_v"},
      {p.warn_lv_cell_v < p.warn_hv_cell_v, "warn_lv_cell_v < warn_hv_cell_v"},
      {angle(p.lv_deg), "lv_deg in [0, 15]"},
      {rate(p.lv_rate_dps), "lv_rate_dps in (0, 100]"},
      {in(p.lv_filter_s, T(0), T(60)), "lv_filter_s in [0, 60]"},
      {in(p.lv_release_v, T(0), T(1)), "lv_release_v in [0, 1]"},
      {p.temp_motor_c <= T(250), "temp_motor_c <= 250"},
      {p.warn_temp_motor_c > T(-50), "warn_temp_motor_c > -50"},
      {p.warn_temp_motor_c < p.temp_motor_c, "warn_temp_motor_c < temp_motor_c"},
      {angle(p.temp_deg), "temp_deg in [0, 15]"},
      {rate(p.temp_rate_dps), "temp_rate_dps in (0, 100]"},
      {in(p.walk_kmh, T(0), T(50)), "walk_kmh in [0, 50]"},
      {in_open_low(p.stop_deg, T(0), T(15)), "stop_deg in (0, 15]"},
      {in_open_low(p.stop_gain_deg_per_kmh, T(0), T(10)), "stop_gain_deg_per_kmh in (0, 10]"},
      {rate(p.stop_rate_dps), "stop_rate_dps in (0, 100]"},
      {in_open_low(p.stop_done_kmh, T(0), T(10)), "stop_done_kmh in (0, 10]"},
      {in(p.stop_hold_s, T(0), T(5)), "stop_hold_s in [0, 5]"},
      {in(p.rate_track_s, T(0.001), T(1)), "rate_track_s in [0.001, 1]"},
      {in(p.bias_tau_s, T(0.1), T(1000)), "bias_tau_s in [0.1, 1000]"},
      {in_open_low(p.dead_reckon_s, T(0), T(120)), "dead_reckon_s in (0, 120]"},
      {in(p.half_pad_kmh, T(0), T(50)), "half_pad_kmh in [0, 50]"},
      {in(p.half_pad_hold_s, T(0), T(5)), "half_pad_hold_s in [0, 5]"},
      {in(p.quickstop_kmh, T(0), T(10)), "quickstop_kmh in [0, 10]"},
      {in_open_low(p.quickstop_deg, T(0), T(90)), "quickstop_deg in (0, 90]"},
      {in(p.warn_hold_s, T(0), T(5)), "warn_hold_s in [0, 5]"},
  };
  for (const Rule& r : rules)
    if (!r.ok) return r.name;
  return nullptr;
}

/// Every field of two parameter sets side by side, in one order: f(a.x, b.x) for each. The one
/// list of SupervisorParams' fields, for copying between precisions and for the serial link,
/// which carries them to the target (link::ConfigMsg).
template <typename A, typename B, typename F> constexpr void for_each_param(A& a, B& b, F&& f) {
  f(a.engage_pitch_deg, b.engage_pitch_deg);
  f(a.soft_start_s, b.soft_start_s);
  f(a.max_duty, b.max_duty);
  f(a.pitch_limit_deg, b.pitch_limit_deg);
  f(a.pitch_hold_s, b.pitch_hold_s);
  f(a.rider_off_hold_s, b.rider_off_hold_s);
  f(a.max_dt_s, b.max_dt_s);
  f(a.adc_max_code, b.adc_max_code);
  f(a.rate_range_dps, b.rate_range_dps);
  f(a.range_hold_s, b.range_hold_s);
  f(a.stuck_s, b.stuck_s);
  f(a.comp_tau_s, b.comp_tau_s);
  f(a.disagree_deg, b.disagree_deg);
  f(a.disagree_hold_s, b.disagree_hold_s);
  f(a.pushback_duty, b.pushback_duty);
  f(a.pushback_deg, b.pushback_deg);
  f(a.pushback_rate_dps, b.pushback_rate_dps);
  f(a.pushback_release_dps, b.pushback_release_dps);
  f(a.warn_duty, b.warn_duty);
  f(a.speed_kmh, b.speed_kmh);
  f(a.warn_speed_kmh, b.warn_speed_kmh);
  f(a.speed_deg, b.speed_deg);
  f(a.speed_rate_dps, b.speed_rate_dps);
  f(a.cells, b.cells);
  f(a.hv_cell_v, b.hv_cell_v);
  f(a.warn_hv_cell_v, b.warn_hv_cell_v);
  f(a.hv_deg, b.hv_deg);
  f(a.hv_rate_dps, b.hv_rate_dps);
  f(a.lv_cell_v, b.lv_cell_v);
  f(a.warn_lv_cell_v, b.warn_lv_cell_v);
  f(a.lv_deg, b.lv_deg);
  f(a.lv_rate_dps, b.lv_rate_dps);
  f(a.lv_filter_s, b.lv_filter_s);
  f(a.lv_release_v, b.lv_release_v);
  f(a.temp_motor_c, b.temp_motor_c);
  f(a.warn_temp_motor_c, b.warn_temp_motor_c);
  f(a.temp_deg, b.temp_deg);
  f(a.temp_rate_dps, b.temp_rate_dps);
  f(a.walk_kmh, b.walk_kmh);
  f(a.stop_deg, b.stop_deg);
  f(a.stop_gain_deg_per_kmh, b.stop_gain_deg_per_kmh);
  f(a.stop_rate_dps, b.stop_rate_dps);
  f(a.stop_done_kmh, b.stop_done_kmh);
  f(a.stop_hold_s, b.stop_hold_s);
  f(a.rate_track_s, b.rate_track_s);
  f(a.bias_tau_s, b.bias_tau_s);
  f(a.dead_reckon_s, b.dead_reckon_s);
  f(a.half_pad_kmh, b.half_pad_kmh);
  f(a.half_pad_hold_s, b.half_pad_hold_s);
  f(a.quickstop_kmh, b.quickstop_kmh);
  f(a.quickstop_deg, b.quickstop_deg);
  f(a.warn_hold_s, b.warn_hold_s);
}

/// The same thresholds in another precision (the host's double scenario to the target's float).
template <typename To, typename From>
constexpr SupervisorParams<To> convert_params(const SupervisorParams<From>& from) {
  SupervisorParams<To> to{};
  for_each_param(to, from,
                 [](auto& t, const auto& f) { t = static_cast<std::remove_cvref_t<decltype(t)>>(f); });
  return to;
}

} // namespace amlfc::core
