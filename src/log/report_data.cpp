// SPDX-License-Identifier: Apache-2.0
// The report's ride-log data (docs/REPORT.md, "Ride log").
#include "log/report_data.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include <nlohmann/json.hpp>

#include "log/margin.hpp"

namespace amlfc::ridelog {

namespace {

nlohmann::ordered_json num(double x) { return std::isfinite(x) ? nlohmann::ordered_json(x) : nullptr; }

nlohmann::ordered_json nums(const std::vector<double>& xs) {
  auto out = nlohmann::ordered_json::array();
  for (double x : xs) out.push_back(num(x));
  return out;
}

} // namespace

std::string report_json(const RideLog& log, const LogSummary& summary, const FitResult& fit,
                        const Validation& val, const sim::Scenario& vehicle_s, const std::string& vehicle) {
  nlohmann::ordered_json j;
  j["file"] = log.file;
  j["vehicle"] = vehicle;
  j["summary"] = nlohmann::ordered_json::parse(summary_json(summary));
  j["fit"] = nlohmann::ordered_json::parse(fit_json(fit, val));
  j["margin"] = nlohmann::ordered_json::parse(margin_json(margin(vehicle_s)));
  const MarginTable at_log = margin(vehicle_s, {val.soc});
  j["margin_at_log"] = nlohmann::ordered_json::parse(margin_json(at_log));

  // The log's held-out rows beside the twin's prediction there; power where the log has none is
  // its voltage times its current, as the twin's is.
  std::vector<double> t, cur, volt, pow;
  const bool has_current = log.has("current_a"), has_power = log.has("power_w");
  std::size_t k = 0;
  for (double ts : val.t_s) {
    while (k < log.size() && log.t_s[k] < ts) ++k;
    if (k >= log.size()) break;
    t.push_back(ts);
    const double i = has_current ? log.at("current_a")[k] : std::nan("");
    const double v = log.at("voltage_v")[k];
    cur.push_back(i);
    volt.push_back(v);
    pow.push_back(has_power && std::isfinite(log.at("power_w")[k]) ? log.at("power_w")[k] : v * i);
  }
  std::vector<double> pred_p;
  for (std::size_t n = 0; n < t.size(); ++n) pred_p.push_back(val.current_a[n] * val.voltage_v[n]);
  auto& r = j["replay"];
  r["t_s"] = nums(t);
  r["measured"] = {{"current_a", nums(cur)}, {"voltage_v", nums(volt)}, {"power_w", nums(pow)}};
  const auto rows = static_cast<std::ptrdiff_t>(t.size()); // the replay's rows of the log
  r["predicted"] = {{"current_a", nums({val.current_a.begin(), val.current_a.begin() + rows})},
                    {"voltage_v", nums({val.voltage_v.begin(), val.voltage_v.begin() + rows})},
                    {"power_w", nums(pred_p)}};

  // The needed duty against speed at the replay's state of charge, up to past the limit's speed.
  double v_hi_kmh = 10;
  for (const auto& row : at_log.rows)
    if (std::isfinite(row.limit_kmh)) v_hi_kmh = std::max(v_hi_kmh, row.limit_kmh);
  v_hi_kmh = 5 * std::ceil(1.15 * v_hi_kmh / 5);
  auto& d = j["duty"];
  d["soc"] = val.soc;
  std::vector<double> speeds;
  for (int n = 0; n <= 200; ++n) speeds.push_back(v_hi_kmh * n / 200);
  d["speed_kmh"] = nums(speeds);
  d["curves"] = nlohmann::ordered_json::object();
  for (const MarginRide& ride : margin_rides()) {
    std::vector<double> duty;
    for (double v : speeds)
      duty.push_back(needed_duty(vehicle_s, val.soc, v / 3.6, ride.accel_mps2, ride.grade_pct));
    d["curves"][ride.name] = nums(duty);
  }
  return j.dump();
}

} // namespace amlfc::ridelog
