// SPDX-License-Identifier: Apache-2.0
// The held-out part of a log through the twin (docs/LOGS.md, "Validation").
#include "log/replay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "log/twin_log.hpp"
#include "model/battery.hpp"
#include "sim/runner.hpp"

namespace amlfc::ridelog {

namespace {

/// The state of charge whose open-circuit voltage is `ocv_v` on `cells` cells (bisection on the
/// increasing cell curve).
double soc_of(double ocv_v, double cells) {
  double lo = 0, hi = 1;
  for (int k = 0; k < 60; ++k) {
    const double mid = (lo + hi) / 2;
    (cells * model::cell_ocv_v(mid) < ocv_v ? lo : hi) = mid;
  }
  return (lo + hi) / 2;
}

} // namespace

Validation validate_fit(const RideLog& log, const LogSummary& summary, const FitResult& fit,
                        const sim::Scenario& vehicle, const sim::ControllerChoice& controller) {
  Validation out;
  std::size_t k0 = 0;
  while (k0 < log.size() && log.t_s[k0] <= fit.fitted_until_s) ++k0;
  if (k0 + 10 >= log.size()) return out;
  out.from_s = log.t_s[k0];
  out.to_s = log.t_s.back();
  const auto& v_kmh = log.at("speed_kmh");
  const auto& volt = log.at("voltage_v");

  sim::Scenario s = vehicle;
  s.name = "log_replay";
  s.run.duration_s = std::floor((out.to_s - out.from_s) / s.run.control_period_s) * s.run.control_period_s;
  // The rider's speed profile: the log's speed averaged over each second (its noise and 5 Hz steps
  // would otherwise become lean commands).
  s.lean.speed_profile.clear();
  for (double t = 0; t <= out.to_s - out.from_s + 1e-9; t += 1) {
    double sum = 0;
    int m = 0;
    for (std::size_t k = k0; k < log.size(); ++k) {
      const double dt = log.t_s[k] - out.from_s - t;
      if (dt >= -0.5 && dt < 0.5 && std::isfinite(v_kmh[k])) sum += std::max(0.0, v_kmh[k]), ++m;
    }
    if (m > 0) s.lean.speed_profile.push_back({t, sum / m});
  }
  if (s.lean.speed_profile.size() < 2) return out;
  s.initial.v_mps = s.lean.speed_profile.front().value / 3.6;
  s.road.grade_pct = 0;
  s.road.grade_profile.clear();
  const double i0 =
      log.ch.count("current_a") && std::isfinite(log.at("current_a")[k0]) ? log.at("current_a")[k0] : 0;
  s.battery.soc_initial = soc_of(volt[k0] + s.battery.r_int_ohm * i0, s.battery.cells);
  out.soc = s.battery.soc_initial;
  s.run.rmse_samples = 1e9;
  const sim::RunResult r = sim::run(s, controller, true);
  out.fell = r.metrics.fell;

  struct Ch {
    const char* name;
    bool use;
  };
  const Ch chans[] = {{"current_a", measured(summary, "current_a")},
                      {"voltage_v", true},
                      {"pwm_pct", measured(summary, "pwm_pct")}};
  for (const Ch& c : chans) {
    if (!c.use) continue;
    const auto& y = log.at(c.name);
    double mean = 0;
    std::size_t nm = 0;
    for (std::size_t k = 0; k < k0; ++k)
      if (std::isfinite(y[k])) mean += y[k], ++nm;
    mean /= static_cast<double>(std::max<std::size_t>(nm, 1));
    ChannelError e;
    e.channel = c.name;
    double se = 0, sn = 0;
    for (std::size_t k = k0; k < log.size(); ++k) {
      const double t = log.t_s[k] - out.from_s;
      const auto idx = static_cast<std::size_t>(std::lround(t / s.run.control_period_s));
      if (idx >= r.samples.size() || !std::isfinite(y[k])) continue;
      const sim::Sample& smp = r.samples[idx];
      const double pred = c.name == std::string("current_a")   ? battery_current_a(smp, s.wip)
                          : c.name == std::string("voltage_v") ? smp.battery_v
                                                               : 100 * smp.duty_needed;
      const double err = pred - y[k], naive = mean - y[k];
      se += err * err;
      sn += naive * naive;
      e.max = std::max(e.max, std::abs(err));
      e.naive_max = std::max(e.naive_max, std::abs(naive));
      ++e.rows;
    }
    if (e.rows == 0) continue;
    e.rms = std::sqrt(se / static_cast<double>(e.rows));
    e.naive_rms = std::sqrt(sn / static_cast<double>(e.rows));
    out.errors.push_back(e);
  }
  for (std::size_t k = k0; k < log.size(); ++k) {
    const auto idx =
        static_cast<std::size_t>(std::lround((log.t_s[k] - out.from_s) / s.run.control_period_s));
    if (idx >= r.samples.size()) break;
    out.t_s.push_back(log.t_s[k]);
    out.current_a.push_back(battery_current_a(r.samples[idx], s.wip));
    out.voltage_v.push_back(r.samples[idx].battery_v);
    out.pwm_pct.push_back(100 * r.samples[idx].duty_needed);
  }
  return out;
}

std::string validation_text(const Validation& v) {
  std::ostringstream o;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "held out %.1f..%.1f s, replayed through the twin (the log's speed as the rider's profile; "
                "grade unknown, taken as level)%s\n",
                v.from_s, v.to_s, v.fell ? "; the twin FELL during the replay" : "");
  o << buf;
  o << "  channel      rows   twin RMS   twin max  naive RMS  naive max  (naive: the fit part's mean)\n";
  for (const auto& e : v.errors) {
    std::snprintf(buf, sizeof buf, "  %-10s %6zu %10.3f %10.3f %10.3f %10.3f\n", e.channel.c_str(), e.rows,
                  e.rms, e.max, e.naive_rms, e.naive_max);
    o << buf;
  }
  return o.str();
}

namespace {
nlohmann::ordered_json num(double x) { return std::isfinite(x) ? nlohmann::ordered_json(x) : nullptr; }
} // namespace

std::string fit_json(const FitResult& f, const Validation& v) {
  nlohmann::ordered_json j;
  j["fitted_rows"] = f.rows_fitted;
  j["fitted_until_s"] = f.fitted_until_s;
  auto& ps = j["params"];
  ps = nlohmann::ordered_json::object();
  for (const auto& p : f.params)
    ps[p.key] = {{"identified", p.identified}, {"value", num(p.value)}, {"sd", num(p.sd)},
                 {"base", num(p.base)},        {"unit", p.unit},        {"why", p.why}};
  j["soc_curve"] = nlohmann::ordered_json::array();
  for (const auto& s : f.soc_curve)
    j["soc_curve"].push_back({{"level_pct", s.level_pct}, {"cell_v", s.cell_v}, {"rows", s.samples}});
  j["notes"] = f.notes;
  auto& val = j["validation"];
  val = {
      {"from_s", v.from_s}, {"to_s", v.to_s}, {"soc", v.soc}, {"fell", v.fell}, {"grade", "unknown: level"}};
  val["errors"] = nlohmann::ordered_json::object();
  for (const auto& e : v.errors)
    val["errors"][e.channel] = {{"rows", e.rows},
                                {"rms", e.rms},
                                {"max", e.max},
                                {"naive_rms", e.naive_rms},
                                {"naive_max", e.naive_max}};
  return j.dump();
}

} // namespace amlfc::ridelog
