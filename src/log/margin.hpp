// SPDX-License-Identifier: Apache-2.0
#pragma once
/// The nosedive margin of a vehicle (docs/LOGS.md, "Margin"): from the drive's voltage headroom
/// and the pack's sag, the speed at which the duty a ride needs reaches the supervisor's pushback
/// duty and the drive's limit, for states of charge and three rides, and the current at 25 km/h at
/// which the limit is reached. Steady state, upright: the pendulum's lean and the rider's swings
/// are not in it.

#include <string>
#include <vector>

#include "sim/scenario.hpp"

namespace amlfc::ridelog {

/// A ride the margin is computed for: an acceleration along a grade.
struct MarginRide {
  std::string name;
  double accel_mps2 = 0, grade_pct = 0;
};
inline const std::vector<MarginRide>& margin_rides() {
  static const std::vector<MarginRide> r{{"steady", 0, 0}, {"accel_1mps2", 1, 0}, {"climb_10pct", 0, 10}};
  return r;
}
inline constexpr double kMarginSocs[] = {1.0, 0.8, 0.5, 0.3, 0.1};

struct MarginRow {
  double soc = 0;
  std::string ride;
  double pushback_kmh = 0, limit_kmh = 0; // 0: reached at standstill
};
struct MarginTable {
  double pushback_duty = 0, duty_limit = 0;
  std::vector<MarginRow> rows;
  // The motor current at 25 km/h (steady, level) at which the needed duty reaches the limit, by
  // state of charge; NaN if the pack cannot supply the power before.
  std::vector<double> soc_25, current_at_limit_25_a;
};

/// The duty `s`'s vehicle needs at speed v_mps, accelerating by accel_mps2 up grade_pct, at the
/// state of charge soc; the motor current it takes in current_a (if given). Infinite past the
/// pack's maximum power.
double needed_duty(const sim::Scenario& s, double soc, double v_mps, double accel_mps2, double grade_pct,
                   double* current_a = nullptr);
/// The duty a motor current current_a needs at v_mps and soc (the winding's i R + K_e n omega over
/// the pack's terminal voltage at that load).
double duty_at_current(const sim::Scenario& s, double soc, double v_mps, double current_a);

/// The table at kMarginSocs, or at the states of charge given (0..1), in their order.
MarginTable margin(const sim::Scenario& s);
MarginTable margin(const sim::Scenario& s, const std::vector<double>& socs);
std::string margin_text(const MarginTable& m);
std::string margin_json(const MarginTable& m);

} // namespace amlfc::ridelog
