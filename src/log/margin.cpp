// SPDX-License-Identifier: Apache-2.0
// The nosedive margin from the drive's voltage headroom (docs/LOGS.md, "Margin").
#include "log/margin.hpp"

#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "model/battery.hpp"
#include "model/drive.hpp"

namespace amlfc::ridelog {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

model::Battery battery_at(const sim::Scenario& s, double soc) {
  model::BatteryParams b = s.battery;
  b.soc_initial = soc;
  return model::Battery(b);
}

/// The needed duty of a motor current at speed, on the pack at soc (or the constant supply).
double duty_of(const sim::Scenario& s, const model::Battery& bat, double v_mps, double i_a) {
  const model::WipParams& p = s.wip;
  const double omega = v_mps / p.wheel_radius_m;
  const double emf_v = p.motor_ke_v_s_per_rad * p.gear_ratio * omega;
  const double p_wheel_w = p.gear_efficiency * p.gear_ratio * p.motor_kt_nm_per_a * i_a * omega;
  const double power_w =
      model::supply_power_w(emf_v * i_a, p_wheel_w, i_a * i_a * p.motor_resistance_ohm, p.gear_efficiency);
  double supply_v = p.supply_v;
  if (s.battery.enabled) {
    const model::BatteryPoint pt = bat.at(power_w);
    if (pt.overloaded) return kInf;
    supply_v = pt.voltage_v;
  }
  return (i_a * p.motor_resistance_ohm + emf_v) / supply_v;
}

/// The smallest x in [lo, hi] with f(x) >= target for an increasing f; lo if f(lo) does, NaN if
/// f(hi) does not.
template <typename F> double crossing(F f, double target, double lo, double hi) {
  if (f(lo) >= target) return lo;
  if (f(hi) < target) return std::nan("");
  for (int k = 0; k < 100; ++k) {
    const double mid = (lo + hi) / 2;
    (f(mid) >= target ? hi : lo) = mid;
  }
  return (lo + hi) / 2;
}

} // namespace

double duty_at_current(const sim::Scenario& s, double soc, double v_mps, double current_a) {
  return duty_of(s, battery_at(s, soc), v_mps, current_a);
}

double needed_duty(const sim::Scenario& s, double soc, double v_mps, double accel_mps2, double grade_pct,
                   double* current_a) {
  const model::WipParams& p = s.wip;
  const double m_kg = p.wheel_mass_kg + p.body_mass_kg + p.rider_mass_kg;
  const double r = p.wheel_radius_m;
  const double alpha = std::atan(grade_pct / 100);
  // The forces along the road a steady, upright ride must overcome; the wheel's inertia adds to
  // the mass it accelerates.
  const double air = v_mps + s.environment.wind_mps;
  const double force_n =
      s.road.crr * m_kg * p.gravity_mps2 * std::cos(alpha) * std::tanh(v_mps / s.road.crr_speed_mps) +
      0.5 * s.road.air_density_kgm3 * s.road.cda_m2 * air * std::abs(air) +
      m_kg * p.gravity_mps2 * std::sin(alpha) + (m_kg + p.wheel_inertia_kgm2 / (r * r)) * accel_mps2;
  const double omega = v_mps / r;
  // tau = eta n K_t i - b_g omega = r F at the wheel.
  const double i_a = (r * force_n + p.gear_friction_nm_s_per_rad * omega) /
                     (p.gear_efficiency * p.gear_ratio * p.motor_kt_nm_per_a);
  if (current_a) *current_a = i_a;
  return duty_of(s, battery_at(s, soc), v_mps, i_a);
}

MarginTable margin(const sim::Scenario& s) {
  return margin(s, std::vector<double>(std::begin(kMarginSocs), std::end(kMarginSocs)));
}

MarginTable margin(const sim::Scenario& s, const std::vector<double>& socs) {
  MarginTable m;
  m.pushback_duty = s.supervisor.pushback_duty;
  m.duty_limit = s.drive.duty_limit;
  for (double soc : socs) {
    for (const MarginRide& ride : margin_rides()) {
      auto f = [&](double v) { return needed_duty(s, soc, v, ride.accel_mps2, ride.grade_pct); };
      MarginRow row{soc, ride.name, 3.6 * crossing(f, m.pushback_duty, 0, 100),
                    3.6 * crossing(f, m.duty_limit, 0, 100)};
      m.rows.push_back(row);
    }
    const model::Battery bat = battery_at(s, soc);
    const double v25 = 25 / 3.6;
    m.soc_25.push_back(soc);
    m.current_at_limit_25_a.push_back(
        crossing([&](double i) { return duty_of(s, bat, v25, i); }, m.duty_limit, 0, 5000));
  }
  return m;
}

std::string margin_text(const MarginTable& m) {
  std::ostringstream o;
  char buf[256];
  std::snprintf(
      buf, sizeof buf,
      "speed [km/h] at which the needed duty reaches the pushback (%.0f %% PWM) and the limit (%.0f %% "
      "PWM); steady, upright\n",
      100 * m.pushback_duty, 100 * m.duty_limit);
  o << buf << "  SOC    ride           pushback    limit\n";
  for (const auto& r : m.rows) {
    std::snprintf(buf, sizeof buf, "  %3.0f %%  %-12s %9.1f %8.1f\n", 100 * r.soc, r.ride.c_str(),
                  r.pushback_kmh, r.limit_kmh);
    o << buf;
  }
  o << "motor current [A] at 25 km/h at which the limit is reached:";
  for (std::size_t k = 0; k < m.soc_25.size(); ++k) {
    std::snprintf(buf, sizeof buf, " %.0f %%: %.0f A%s", 100 * m.soc_25[k], m.current_at_limit_25_a[k],
                  k + 1 < m.soc_25.size() ? "," : "\n");
    o << buf;
  }
  return o.str();
}

std::string margin_json(const MarginTable& m) {
  nlohmann::ordered_json j;
  j["pushback_duty"] = m.pushback_duty;
  j["pushback_pwm_pct"] = 100 * m.pushback_duty;
  j["duty_limit"] = m.duty_limit;
  j["limit_pwm_pct"] = 100 * m.duty_limit;
  auto num = [](double x) { return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(); };
  j["rows"] = nlohmann::ordered_json::array();
  for (const auto& r : m.rows)
    j["rows"].push_back({{"soc", r.soc},
                         {"ride", r.ride},
                         {"pushback_kmh", num(r.pushback_kmh)},
                         {"limit_kmh", num(r.limit_kmh)}});
  j["current_at_limit_25kmh"] = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < m.soc_25.size(); ++k)
    j["current_at_limit_25kmh"].push_back(
        {{"soc", m.soc_25[k]}, {"current_a", num(m.current_at_limit_25_a[k])}});
  return j.dump();
}

} // namespace amlfc::ridelog
