#pragma once
/// The safety supervisor (docs/SUPERVISOR.md): the state machine between the balance controller and
/// the motor. DISABLED -> READY -> RUNNING -> FAULT(reason); the duty it passes on is 0 in every
/// state but RUNNING and always finite. Header-only and freestanding: no heap, no exceptions, no I/O.
///
/// One step per control period, after the controller: it takes the readings, the rider switch,
/// the controller's duty and the measured period, and returns the duty for the motor and an
/// offset for the angle reference (duty pushback). docs/SUPERVISOR.md has the transition table.
///
/// Recoverable and latched faults. Every FAULT zeroes the motor. pitch_limit and rider_absent
/// are how a ride ends on a healthy vehicle: FAULT goes back to READY once the rider is off the
/// footpad (so lifting a fallen vehicle with the rider still on it does not restart the motor).
/// Every other fault says the loop itself cannot be trusted (bad parameters, late loop, implausible
/// sensor, invalid controller output): it latches until `enable` goes false (disarm or power
/// cycle). In READY the same sensor and timing checks only withhold the engage (`blocked`): a
/// parked vehicle lies on its side, gets carried, and its motor is off anyway.
///
/// Pushback sign (docs/CONVENTIONS.md). Positive duty drives the wheel forward (+y), and at speed the
/// back-EMF alone needs duty ~ K_e n ydot / (r 24 V), so a vehicle running out of duty headroom
/// while driving forward has duty near +1. Slowing it needs ydd < 0. An inverted pendulum held at
/// a steady lean theta needs its base to accelerate toward the lean (ydd = g tan theta), so a
/// sustained deceleration needs theta < 0: the body leans back, nose up. The controller tracks
/// theta_ref, so the offset is -sign(duty) * pushback_deg: negative when driving forward, positive
/// when driving backward. Getting there, the controller first drives the wheel harder forward to
/// pitch the body back (positive duty makes theta'' fall), which needs headroom: hence a
/// threshold below 1 and a rate of a few deg/s.

#include <cmath>
#include <cstdint>
#include <type_traits>

namespace amlfc::core {

enum class SafetyState : std::uint8_t {
  disabled = 0, // not armed; the monitors are reset
  ready,        // armed, motor off, waiting for the engage gate
  running,      // balancing: the controller's duty reaches the motor
  fault,        // motor off; `fault` says why
};

/// Why the supervisor is in FAULT (SupervisorOutput::fault) or why READY does not engage
/// (SupervisorOutput::blocked). Listed in priority order: when several hold in one step, the
/// first is reported (root causes before their consequences: a late loop or a bad sensor makes
/// the controller output and the pitch wrong too).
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
  rider_absent,        // no rider for rider_off_hold_s
  not_level,           // READY only: |theta| >= engage_pitch_deg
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
  }
  return "unknown";
}

/// True for the faults that only `enable` = false clears; pitch_limit and rider_absent clear
/// when the rider is off.
constexpr bool latched(Fault f) {
  return f != Fault::none && f != Fault::pitch_limit && f != Fault::rider_absent && f != Fault::not_level;
}

/// Every threshold, with unit, default and the range valid_params() accepts. Hold times: a
/// condition true in n consecutive steps of dt has held n dt; it trips once n dt >= hold - dt/2
/// (to within half a period, so that rounding in the running sum cannot add a step); hold 0 trips
/// at once. Defaults: open single-wheel firmware (VESC balance) where it gives one (docs/SUPERVISOR.md).
template <typename T> struct SupervisorParams {
  // Engage
  T engage_pitch_deg = T(4); // [deg] engage only with |theta| < this; (0, 30]. Open firmware: 4
  T soft_start_s = T(0.1);   // [s] after the engage the duty limit ramps linearly from 0 to max_duty
                             // over this; [0, 10], 0: no ramp. Short against the unstable pole, or
                             // the lean grows while the limit is low (docs/SUPERVISOR.md)
  T max_duty = T(1);         // [-] duty limit once the ramp is done; (0, 1]
  // Ride-ending faults (recoverable)
  T pitch_limit_deg = T(30);    // [deg] |theta| past this for pitch_hold_s; (engage_pitch_deg, 90].
                                // Some open firmware uses 60 (VESC balance 30): past the
                                // ~23 deg static hold limit this vehicle cannot recover, and 30 stays
                                // inside the +-45 deg inclinometer span
  T pitch_hold_s = T(0.25);     // [s] [0, 5]. Open firmware: 250 ms
  T rider_off_hold_s = T(0.25); // [s] [0, 5]. Open firmware: 250 ms
  // Integrity faults (latched)
  T max_dt_s = T(0.0075);            // [s] a measured period above this is a missed deadline; [1e-4, 1].
                                     // 1.5 Ts: jitter of half a period passes, one missed tick does not
  std::uint16_t adc_max_code = 4095; // [counts] top code of both converters (12-bit, docs/SIMULATOR.md);
                                     // code 0 and this are the rails. 0: no rail checks
  T rate_range_dps = T(300);         // [deg/s] |rate| above this is out of range; (0, 1e4]. The gyro span
  T range_hold_s = T(0.05);          // [s] [0, 5]
  T stuck_s = T(0.5);                // [s] a reading exactly unchanged for this long is stuck (a rail
                                     // reading excepted); [0, 60], 0: no stuck check (noise-free
                                     // sensors repeat themselves)
  T comp_tau_s = T(1);               // [s] time constant of the complementary estimate; (0, 100]. A
                                     // gyro bias b shows as a steady residual -b (tau + dt)
  T disagree_deg = T(10);            // [deg] |inclinometer - estimate| above this disagrees; (0, 90].
                                     // With tau 1 s: a gyro bias or offset of ~10 deg/s
  T disagree_hold_s = T(0.1);        // [s] [0, 5]
  // Duty pushback
  T pushback_duty = T(0.8);      // [-] |duty| above this raises the nose; (0, 1]. Open firmware: 0.8
  T pushback_deg = T(3);         // [deg] size of the offset; [0, 15], 0: no pushback. Open firmware:
                                 // a few degrees
  T pushback_rate_dps = T(3);    // [deg/s] rate away from 0; (0, 100]. VESC tiltback_duty_speed 3
  T pushback_release_dps = T(1); // [deg/s] rate back toward 0; (0, 100]. VESC tiltback_return_speed 1
  friend constexpr bool operator==(const SupervisorParams&, const SupervisorParams&) = default;
};

/// Checked at every step, so it is kept cheap: with finite bounds the comparisons alone refuse a
/// NaN (every comparison with it is false) and an infinity, and need no isfinite of their own.
template <typename T> inline bool valid_params(const SupervisorParams<T>& p) {
  auto in = [](T x, T lo, T hi) { return x >= lo && x <= hi; };
  auto in_open_low = [](T x, T lo, T hi) { return x > lo && x <= hi; };
  return in_open_low(p.engage_pitch_deg, T(0), T(30)) && in(p.soft_start_s, T(0), T(10)) &&
         in_open_low(p.max_duty, T(0), T(1)) && in_open_low(p.pitch_limit_deg, p.engage_pitch_deg, T(90)) &&
         in(p.pitch_hold_s, T(0), T(5)) && in(p.rider_off_hold_s, T(0), T(5)) &&
         in(p.max_dt_s, T(1e-4), T(1)) && in_open_low(p.rate_range_dps, T(0), T(1e4)) &&
         in(p.range_hold_s, T(0), T(5)) && in(p.stuck_s, T(0), T(60)) &&
         in_open_low(p.comp_tau_s, T(0), T(100)) && in_open_low(p.disagree_deg, T(0), T(90)) &&
         in(p.disagree_hold_s, T(0), T(5)) && in_open_low(p.pushback_duty, T(0), T(1)) &&
         in(p.pushback_deg, T(0), T(15)) && in_open_low(p.pushback_rate_dps, T(0), T(100)) &&
         in_open_low(p.pushback_release_dps, T(0), T(100));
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
}

/// The same thresholds in another precision (the host's double scenario to the target's float).
template <typename To, typename From>
constexpr SupervisorParams<To> convert_params(const SupervisorParams<From>& from) {
  SupervisorParams<To> to{};
  for_each_param(to, from,
                 [](auto& t, const auto& f) { t = static_cast<std::remove_cvref_t<decltype(t)>>(f); });
  return to;
}

/// One control instant. The defaults are the safe values: a default input never engages.
template <typename T> struct SupervisorInput {
  bool enable = false;              // arming switch; false disarms from any state and clears any fault
  T dt_s = T(0);                    // [s] measured time since the previous step. A period, not a time
                                    // stamp: a float time stamp loses the 5 ms resolution after ~9 h
  bool deadline_missed = false;     // the scheduler's flag: the previous step overran its deadline
  T theta_deg = T(0);               // [deg] inclinometer reading, theta > 0 forward (docs/CONVENTIONS.md)
  T rate_dps = T(0);                // [deg/s] gyro reading
  std::uint16_t tilt_counts = 2048; // [counts] the ADC codes the readings came from (rail checks)
  std::uint16_t gyro_counts = 2048;
  bool rider_present = false; // footpad switch
  T duty = T(0);              // [-] the controller's duty command (docs/CONVENTIONS.md: duty = -k_out U)
  bool duty_valid = false;    // the controller's status was ok
  // Current (torque) drive, docs/RIDING.md: the command is a share of the drive's full current, and
  // what runs out is the voltage, so the pushback watches the duty the drive reports it needs.
  bool watch_drive_duty = false; // false: the pushback watches the command (duty mode)
  T drive_duty = T(0);           // [-] the drive's needed duty (signed); not finite: the command is watched
};

template <typename T> struct SupervisorOutput {
  T duty = T(0);                 // [-] to the motor: 0 unless RUNNING, within +-duty_limit, finite
  T theta_ref_offset_deg = T(0); // [deg] add to theta_ref; 0 unless RUNNING
  T duty_limit = T(0);           // [-] soft-start limit this step; 0 unless RUNNING
  SafetyState state = SafetyState::disabled;
  Fault fault = Fault::none;   // the reason, in FAULT; none otherwise
  Fault blocked = Fault::none; // in READY: the first check that withheld the engage; none otherwise
  bool pushback = false;       // |duty| above pushback_duty this step
};

/// Everything that changes. A default state is DISABLED.
template <typename T> struct SupervisorState {
  SafetyState state = SafetyState::disabled;
  Fault fault = Fault::none;
  T running_s = T(0);  // [s] time since the engage, saturated at soft_start_s
  T offset_deg = T(0); // [deg] pushback offset
  // Monitors (READY and RUNNING)
  bool seeded = false;     // the estimate and the previous readings hold a sample
  T estimate_deg = T(0);   // [deg] complementary estimate of theta
  T last_theta_deg = T(0); // previous readings, for the stuck check
  T last_rate_dps = T(0);
  T tilt_same_s = T(0), gyro_same_s = T(0); // [s] how long each reading has not changed
  T range_s = T(0), disagree_s = T(0);      // [s] how long each condition has held
  T pitch_s = T(0), rider_off_s = T(0);
};

/// A state as if the rider had engaged long ago: RUNNING with the soft start done. For a
/// simulation that starts mid-ride (a 15 deg initial lean is past the engage gate).
template <typename T> constexpr SupervisorState<T> running_state(const SupervisorParams<T>& p) {
  SupervisorState<T> s{};
  s.state = SafetyState::running;
  s.running_s = p.soft_start_s;
  return s;
}

/// What the monitors computed, for logs and tests.
template <typename T> struct SupervisorTelemetry {
  T residual_deg = T(0);        // [deg] inclinometer - predicted estimate (0 where a rail agrees,
                                // or when the rate is out of range and judges nothing)
  T estimate_deg = T(0);        // [deg] complementary estimate after this step
  T pushback_target_deg = T(0); // [deg] where the offset is heading
};

namespace supervisor_detail {

template <typename T> constexpr T magnitude(T x) { return x < T(0) ? -x : x; }
template <typename T> constexpr T lesser(T a, T b) { return b < a ? b : a; }
template <typename T> constexpr T clamp_to(T x, T lo, T hi) { return x < lo ? lo : (x > hi ? hi : x); }

/// Time `cond` has held, saturated at hold_s; true once it has held for hold_s (see SupervisorParams).
template <typename T> inline bool held(bool cond, T& timer_s, T hold_s, T dt_s) {
  timer_s = cond ? lesser(timer_s + dt_s, hold_s) : T(0);
  return cond && timer_s + T(0.5) * dt_s >= hold_s;
}

/// The checks of one step: instantaneous conditions (what READY withholds the engage on) and
/// the held ones (what RUNNING faults on).
struct Checks {
  bool tilt_rail = false; // the inclinometer at a rail: the angle is at least that far out
  bool non_finite = false;
  bool range_now = false, range_held = false;
  bool stuck = false;
  bool disagree_now = false, disagree_held = false;
};

template <typename T>
inline Checks monitor(const SupervisorParams<T>& p, SupervisorState<T>& s, const SupervisorInput<T>& in, T dt,
                      SupervisorTelemetry<T>& tel) {
  Checks c;
  const bool rails = p.adc_max_code > 0;
  auto at_rail = [&](std::uint16_t k) { return rails && (k == 0 || k >= p.adc_max_code); };
  const bool tilt_low = at_rail(in.tilt_counts) && in.tilt_counts == 0;
  const bool tilt_high = at_rail(in.tilt_counts) && in.tilt_counts != 0;
  const bool gyro_rail = at_rail(in.gyro_counts);
  c.tilt_rail = tilt_low || tilt_high;
  c.non_finite = !std::isfinite(in.theta_deg) || !std::isfinite(in.rate_dps);
  if (c.non_finite) {
    // Nothing to judge; the next finite sample starts the monitors afresh.
    s.seeded = false;
    s.tilt_same_s = s.gyro_same_s = s.range_s = s.disagree_s = T(0);
    tel.estimate_deg = s.estimate_deg;
    return c;
  }
  c.range_now = gyro_rail || magnitude(in.rate_dps) > p.rate_range_dps;
  c.range_held = held(c.range_now, s.range_s, p.range_hold_s, dt);
  if (!s.seeded) {
    s.seeded = true;
    s.estimate_deg = in.theta_deg;
    s.last_theta_deg = in.theta_deg;
    s.last_rate_dps = in.rate_dps;
    s.tilt_same_s = s.gyro_same_s = s.disagree_s = T(0);
    tel.estimate_deg = s.estimate_deg;
    return c;
  }
  // Stuck: exactly the same reading as last step. A clipped reading is constant by nature; the
  // pitch and range checks judge it.
  const bool tilt_same = in.theta_deg == s.last_theta_deg && !tilt_low && !tilt_high;
  const bool gyro_same = in.rate_dps == s.last_rate_dps && !gyro_rail;
  s.last_theta_deg = in.theta_deg;
  s.last_rate_dps = in.rate_dps;
  if (p.stuck_s > T(0)) {
    const bool a = held(tilt_same, s.tilt_same_s, p.stuck_s, dt);
    const bool b = held(gyro_same, s.gyro_same_s, p.stuck_s, dt);
    c.stuck = a || b;
  }
  // Complementary estimate: predict with the gyro, correct toward the inclinometer with time
  // constant tau (gain dt / (tau + dt), stable for any dt). The residual before the correction is
  // what disagrees. An inclinometer at a rail only says the angle is at least that far out: an
  // estimate beyond the rail agrees with it. A clipped or implausible rate is not integrated
  // (the estimate holds and follows the inclinometer) and judges nothing: the range check has it.
  const T predicted = s.estimate_deg + (c.range_now ? T(0) : in.rate_dps * dt);
  T r = in.theta_deg - predicted;
  if ((tilt_high && r < T(0)) || (tilt_low && r > T(0))) r = T(0);
  s.estimate_deg = predicted + dt / (p.comp_tau_s + dt) * r;
  tel.estimate_deg = s.estimate_deg;
  if (c.range_now) return c;
  tel.residual_deg = r;
  c.disagree_now = magnitude(r) > p.disagree_deg;
  c.disagree_held = held(c.disagree_now, s.disagree_s, p.disagree_hold_s, dt);
  return c;
}

template <typename T> inline void reset_monitors(SupervisorState<T>& s) {
  const SafetyState state = s.state;
  const Fault fault = s.fault;
  s = SupervisorState<T>{};
  s.state = state;
  s.fault = fault;
}

template <typename T> inline SupervisorOutput<T> stopped(const SupervisorState<T>& s, Fault blocked) {
  SupervisorOutput<T> out{};
  out.state = s.state;
  out.fault = s.state == SafetyState::fault ? s.fault : Fault::none;
  out.blocked = blocked;
  return out;
}

} // namespace supervisor_detail

/// One step, after the controller's. Transitions (one per step; the output reflects the new state):
///   any    -> FAULT(bad_params)  params invalid
///   any    -> DISABLED           enable false (clears every fault, resets the monitors)
///   DISABLED -> READY            enable (the monitors start with the next step)
///   READY  -> RUNNING            rider present, |theta| < engage_pitch_deg, no sensor or timing
///                                condition now; the engage step commands 0 (the ramp starts there)
///   RUNNING -> FAULT(reason)     the first held fault of Fault's priority order
///   FAULT  -> READY              a recoverable fault (pitch_limit, rider_absent) and the rider off
/// In RUNNING, k steps after the engage: duty = clamp(duty_in, +-L) with
/// L = max_duty min(1, k dt / soft_start_s), and the pushback offset moves toward
/// -sign(duty) pushback_deg while |duty| > pushback_duty (else toward 0), at most
/// pushback_rate_dps dt per step away from 0 and pushback_release_dps dt toward 0.
template <typename T>
inline SupervisorOutput<T> step(const SupervisorParams<T>& p, SupervisorState<T>& s,
                                const SupervisorInput<T>& in, SupervisorTelemetry<T>* telemetry = nullptr) {
  namespace d = supervisor_detail;
  SupervisorTelemetry<T> tel_local;
  SupervisorTelemetry<T>& tel = telemetry ? *telemetry : tel_local;
  tel = {};
  if (!valid_params(p)) {
    s = SupervisorState<T>{};
    s.state = SafetyState::fault;
    s.fault = Fault::bad_params;
    return d::stopped(s, Fault::none);
  }
  if (!in.enable) {
    s = SupervisorState<T>{};
    return d::stopped(s, Fault::none);
  }
  switch (s.state) {
  case SafetyState::disabled:
    s = SupervisorState<T>{};
    s.state = SafetyState::ready;
    return d::stopped(s, Fault::none);
  case SafetyState::fault:
    if (!latched(s.fault) && !in.rider_present) {
      d::reset_monitors(s);
      s.state = SafetyState::ready;
      s.fault = Fault::none;
    }
    return d::stopped(s, Fault::none);
  case SafetyState::ready:
  case SafetyState::running: break;
  }

  const bool dt_finite = std::isfinite(in.dt_s) && in.dt_s > T(0);
  const bool late = !dt_finite || in.dt_s > p.max_dt_s || in.deadline_missed;
  const T dt = dt_finite ? d::lesser(in.dt_s, p.max_dt_s) : T(0); // what the timers advance by
  const d::Checks c = d::monitor(p, s, in, dt, tel);
  const T abs_theta = d::magnitude(in.theta_deg);

  if (s.state == SafetyState::ready) {
    // The instantaneous conditions, in Fault's priority order.
    const Fault why = late                                               ? Fault::deadline_missed
                      : c.non_finite                                     ? Fault::sensor_non_finite
                      : c.range_now                                      ? Fault::sensor_out_of_range
                      : c.stuck                                          ? Fault::sensor_stuck
                      : c.disagree_now                                   ? Fault::sensor_disagree
                      : !in.rider_present                                ? Fault::rider_absent
                      : !(abs_theta < p.engage_pitch_deg) || c.tilt_rail ? Fault::not_level
                                                                         : Fault::none;
    if (why != Fault::none) return d::stopped(s, why);
    s.state = SafetyState::running;
    s.running_s = T(0);
    s.offset_deg = T(0);
    s.pitch_s = s.rider_off_s = T(0);
    SupervisorOutput<T> out{};
    out.state = s.state; // the engage step: limit 0, so duty 0
    return out;
  }

  // RUNNING
  const bool pitch_over = !c.non_finite && (abs_theta > p.pitch_limit_deg || c.tilt_rail);
  const bool pitch_held = d::held(pitch_over, s.pitch_s, p.pitch_hold_s, dt);
  const bool rider_held = d::held(!in.rider_present, s.rider_off_s, p.rider_off_hold_s, dt);
  // The held conditions, in Fault's priority order.
  const Fault f = late                                        ? Fault::deadline_missed
                  : c.non_finite                              ? Fault::sensor_non_finite
                  : c.range_held                              ? Fault::sensor_out_of_range
                  : c.stuck                                   ? Fault::sensor_stuck
                  : c.disagree_held                           ? Fault::sensor_disagree
                  : !in.duty_valid || !std::isfinite(in.duty) ? Fault::controller_invalid
                  : pitch_held                                ? Fault::pitch_limit
                  : rider_held                                ? Fault::rider_absent
                                                              : Fault::none;
  if (f != Fault::none) {
    d::reset_monitors(s);
    s.state = SafetyState::fault;
    s.fault = f;
    return d::stopped(s, Fault::none);
  }

  s.running_s = d::lesser(s.running_s + dt, p.soft_start_s);
  const T ramp = p.soft_start_s > T(0) ? s.running_s / p.soft_start_s : T(1);
  const T limit = p.max_duty * ramp;
  const T duty = d::clamp_to(in.duty, -limit, limit);

  // Pushback: toward -sign(duty) pushback_deg above the threshold, else toward 0; rate-limited,
  // faster away from 0 than back (a step that crosses 0 stops at 0 first).
  const T watched = in.watch_drive_duty && std::isfinite(in.drive_duty) ? in.drive_duty : duty;
  const bool push = d::magnitude(watched) > p.pushback_duty;
  const T target = push ? (watched > T(0) ? -p.pushback_deg : p.pushback_deg) : T(0);
  const T o = s.offset_deg;
  const bool outward = (target > o && o >= T(0)) || (target < o && o <= T(0));
  if (outward) {
    const T max_step = p.pushback_rate_dps * dt;
    s.offset_deg = o + d::clamp_to(target - o, -max_step, max_step);
  } else {
    const T max_step = p.pushback_release_dps * dt;
    const T toward = d::clamp_to(target - o, -max_step, max_step);
    s.offset_deg = (o > T(0) && o + toward < T(0)) || (o < T(0) && o + toward > T(0)) ? T(0) : o + toward;
  }
  tel.pushback_target_deg = target;

  SupervisorOutput<T> out{};
  out.duty = duty;
  out.theta_ref_offset_deg = s.offset_deg;
  out.duty_limit = limit;
  out.state = s.state;
  out.pushback = push;
  return out;
}

} // namespace amlfc::core
