// SPDX-License-Identifier: Apache-2.0
// The report's ride-log section (docs/REPORT.md, "Ride log"; docs/LOGS.md): the fit, the twin's
// held-out prediction against the log's, and the duty margin at the log's charge. It draws the JSON
// of the log layer's report_json: the numbers are those amlfc log fit and log margin print.
#include <cmath>
#include <cstdio>
#include <string>

#include "report/page.hpp"

namespace amlfc::report {
namespace {

constexpr std::size_t kLogPoints = 600; // per line: a held-out part of some minutes at 5 Hz

const nlohmann::json& at(const nlohmann::json& j, const char* key) {
  static const nlohmann::json none;
  return j.is_object() && j.contains(key) ? j[key] : none;
}

std::vector<double> values(const nlohmann::json& a) {
  std::vector<double> out;
  if (!a.is_array()) return out;
  for (const auto& x : a) out.push_back(x.is_number() ? x.get<double>() : std::nan(""));
  return out;
}

std::string pct(double soc) { return fixed(100 * soc, 0) + " %"; }

void fit_table(Page& page, const nlohmann::json& fit) {
  page.html += "<table class=\"metrics log-fit\"><thead><tr>" + th("key", "row") + th("value") + th("sd") +
               th("base") + th("unit", "row") + th("identified", "row") + th("how, or why not", "row") +
               "</tr></thead><tbody>\n";
  for (const auto& [key, p] : at(fit, "params").items()) {
    const bool id = bool_at(p, "identified");
    page.html += "<tr><td class=\"row\">" + escape(key) + "</td>" +
                 cell("log-fit", key, "value", fixed(num_at(p, "value"), 4)) +
                 cell("log-fit", key, "sd", id ? fixed(num_at(p, "sd"), 4) : "") +
                 cell("log-fit", key, "base", fixed(num_at(p, "base"), 4)) + "<td class=\"row\">" +
                 escape(str_at(p, "unit", "")) + "</td>" +
                 cell("log-fit", key, "identified", id ? "yes" : "no", "row") + "<td class=\"row note\">" +
                 escape(str_at(p, "why", "")) + "</td></tr>\n";
  }
  page.html += "</tbody></table>\n";
}

void error_table(Page& page, const nlohmann::json& val) {
  page.html += "<table class=\"metrics log-errors\"><thead><tr>" + th("channel", "row") + th("rows") +
               th("twin RMS") + th("twin max") + th("naive RMS") + th("naive max") + "</tr></thead><tbody>\n";
  for (const auto& [ch, e] : at(val, "errors").items()) {
    page.html += "<tr><td class=\"row\">" + escape(ch) + "</td>" +
                 cell("log-validation", ch, "rows", fixed(num_at(e, "rows"), 0));
    for (const char* k : {"rms", "max", "naive_rms", "naive_max"})
      page.html += cell("log-validation", ch, k, fixed(num_at(e, k), 3));
    page.html += "</tr>\n";
  }
  page.html += "</tbody></table>\n";
}

void margin_table(Page& page, const nlohmann::json& m, const std::string& table) {
  page.html += "<table class=\"metrics log-margin\" data-table=\"" + escape(table) + "\"><thead><tr>" +
               th("SOC", "row") + th("ride", "row") + th("pushback [km/h]") + th("limit [km/h]") +
               "</tr></thead><tbody>\n";
  for (const auto& r : at(m, "rows")) {
    const std::string row = fixed(num_at(r, "soc"), 4) + " " + str_at(r, "ride", "");
    page.html += "<tr><td class=\"row\">" + pct(num_at(r, "soc")) + "</td><td class=\"row\">" +
                 escape(str_at(r, "ride", "")) + "</td>" +
                 cell(table, row, "pushback_kmh", fixed(num_at(r, "pushback_kmh"), 1)) +
                 cell(table, row, "limit_kmh", fixed(num_at(r, "limit_kmh"), 1)) + "</tr>\n";
  }
  page.html += "</tbody></table>\n";
}

void replay_charts(Page& page, const nlohmann::json& replay) {
  struct Panel {
    const char *key, *title, *y_label;
  };
  const Panel panels[] = {{"current_a", "battery current", "current [A]"},
                          {"voltage_v", "battery voltage", "voltage [V]"},
                          {"power_w", "battery power", "power [W]"}};
  const auto t = values(at(replay, "t_s"));
  page.html += "<div class=\"panels\">\n";
  for (const auto& panel : panels) {
    Plot p;
    p.id = std::string("log-replay-") + panel.key;
    p.title = std::string("held out: ") + panel.title;
    p.x_label = "time in the log [s]";
    p.y_label = panel.y_label;
    p.max_points = kLogPoints;
    Series logged{"log (measured)", "#555", "", 1.2, t, values(at(at(replay, "measured"), panel.key))};
    Series twin{"twin (predicted)", "#d62728", "", 1.6, t, values(at(at(replay, "predicted"), panel.key))};
    if (logged.y.size() != t.size() || twin.y.size() != t.size()) continue;
    p.series = {logged, twin};
    page.add(p);
  }
  page.html += "</div>\n";
}

void margin_chart(Page& page, const nlohmann::json& duty, const nlohmann::json& at_log) {
  Plot p;
  p.id = "log-margin-duty";
  p.title = "duty needed at " + pct(num_at(duty, "soc")) + " charge (the replay's start)";
  p.x_label = "speed [km/h]";
  p.y_label = "duty [-]";
  const auto v = values(at(duty, "speed_kmh"));
  const char* colors[] = {"#1f77b4", "#ff7f0e", "#2ca02c"};
  std::size_t c = 0;
  const double pushback = num_at(at_log, "pushback_duty"), limit = num_at(at_log, "duty_limit");
  // In the order of log margin's rows (steady, accelerating, climbing), each ride's curve and its
  // pushback and limit speeds as dots.
  for (const auto& r : at(at_log, "rows")) {
    const std::string ride = str_at(r, "ride", "");
    const auto& curve = at(at(duty, "curves"), ride.c_str());
    if (!curve.is_array()) continue;
    Series s{ride, colors[c % 3], "", 1.6, v, values(curve)};
    for (auto& y : s.y)
      if (y > 1.2 * limit) y = std::nan(""); // far past the limit: off the chart
    Series marks{ride + ": pushback, limit",
                 colors[c % 3],
                 "",
                 1.0,
                 {num_at(r, "pushback_kmh"), num_at(r, "limit_kmh")},
                 {pushback, limit},
                 true,
                 false};
    p.series.push_back(s);
    p.series.push_back(marks);
    ++c;
  }
  const double v_end = v.empty() ? 1 : v.back();
  char label[64];
  std::snprintf(label, sizeof label, "pushback duty %g", pushback);
  p.references.push_back({label, "#888", "5 4", 1.2, {0, v_end}, {pushback, pushback}});
  std::snprintf(label, sizeof label, "d_max %g", limit);
  p.references.push_back({label, "#888", "5 4", 1.2, {0, v_end}, {limit, limit}});
  p.legend.push_back({"dots: the speeds of the pushback and the limit", "#555", ""});
  p.fixed_x = true;
  p.x_lo = 0;
  p.x_hi = v_end;
  page.add(p);
}

} // namespace

void ride_log(Page& page, const ReportInput& in) {
  const nlohmann::json& j = in.ride_log;
  if (!j.is_object()) return;
  const auto& sum = at(j, "summary");
  const auto& fit = at(j, "fit");
  const auto& val = at(fit, "validation");
  page.html +=
      "<section id=\"log\"><h2>Ride log: the twin of this wheel</h2>\n<p class=\"note\">" +
      escape(str_at(j, "file", "")) + ": " + fixed(num_at(sum, "rows"), 0) + " rows, " +
      fixed(num_at(sum, "duration_s"), 1) + " s, " + fixed(num_at(sum, "distance_m"), 0) +
      " m (docs/LOGS.md). The fit uses the first " + fixed(num_at(fit, "fitted_until_s"), 1) +
      " s; the rest, " + fixed(num_at(val, "from_s"), 1) + "&ndash;" + fixed(num_at(val, "to_s"), 1) +
      " s, is replayed through the twin with the fit's vehicle (the log's speed as the rider's "
      "profile, the grade unknown and taken as level, from " +
      pct(num_at(val, "soc")) + " charge)" + (bool_at(val, "fell") ? "; the twin FELL in the replay" : "") +
      ". The numbers are those of <code>amlfc log fit --json</code>; naive: the fit part's mean "
      "held.</p>\n<h3>The fit</h3>\n";
  fit_table(page, fit);
  page.html += "<h3>The held-out part: the twin against the log</h3>\n";
  error_table(page, val);
  replay_charts(page, at(j, "replay"));
  page.html += "<h3>The duty margin</h3>\n<p class=\"note\">Of " + escape(str_at(j, "vehicle", "")) +
               ": the speed at which the duty a steady, upright ride needs reaches the pushback and the "
               "drive's limit (<code>amlfc log margin</code>; the lean and the rider's swings are not in it, "
               "so it is an upper bound).</p>\n";
  margin_chart(page, at(j, "duty"), at(j, "margin_at_log"));
  margin_table(page, at(j, "margin_at_log"), "log-margin-at-log");
  margin_table(page, at(j, "margin"), "log-margin");
  page.html += "</section>\n";
}

} // namespace amlfc::report
