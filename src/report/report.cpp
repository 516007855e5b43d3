// SPDX-License-Identifier: Apache-2.0
// The report page: tables, the runs' panels and the rider sweep; AMLFC's adaptation and the rides
// have their own files.
#include "report/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <set>

#include "report/page.hpp"
#include "report/svg.hpp"

namespace amlfc::report {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Points per line after decimation: a run's line has about two per pixel column of its chart.
constexpr std::size_t kRunPoints = 800;

/// The paper's figures of a built-in scenario (docs/SIMULATOR.md), "" for others.
std::string figures_of(const std::string& scenario) {
  static const std::map<std::string, std::string> figs = {{"balance", "Fig. 13, 18, 19"},
                                                          {"nonzero_initial", "Fig. 14, 20"},
                                                          {"move_forward", "Fig. 15, 21"},
                                                          {"parameter_uncertainty", "Fig. 16"},
                                                          {"robustness", "Fig. 17"}};
  const auto it = figs.find(scenario);
  return it == figs.end() ? "" : " (the paper's " + it->second + ")";
}

const char* const kStyle = R"CSS(
body { font: 14px/1.45 "DejaVu Sans", sans-serif; color: #222; margin: 0 auto; max-width: 1180px; padding: 0 16px 40px; }
h1 { font-size: 22px; margin: 18px 0 4px; } h2 { font-size: 18px; margin: 28px 0 8px; border-bottom: 1px solid #ccc; }
h3 { font-size: 15px; margin: 18px 0 6px; } p.note { color: #555; margin: 4px 0; max-width: 980px; }
nav a { margin-right: 14px; }
table { border-collapse: collapse; margin: 8px 0 4px; font-variant-numeric: tabular-nums; }
.wide { max-width: 100%; overflow-x: auto; } table.ride th { white-space: normal; min-width: 4.5em; }
th, td { padding: 3px 8px; border-bottom: 1px solid #e3e3e3; text-align: right; white-space: nowrap; }
th { background: #f4f4f4; font-weight: 600; } th.row, td.row { text-align: left; }
td.paper { color: #555; font-style: italic; background: #f7f3e8; }
tr.first td { border-top: 1px solid #aaa; }
td.fell, tr.fell td { color: #b00020; font-weight: 600; }
.panels { display: flex; flex-wrap: wrap; gap: 6px 14px; }
svg.plot { font: 11px "DejaVu Sans", sans-serif; background: #fff; }
svg.plot .title { font-size: 12.5px; font-weight: 600; }
svg.plot .grid line { stroke: #ebebeb; } svg.plot .frame { fill: none; stroke: #999; }
svg.plot .fell-label { fill: #b00020; }
figure { margin: 10px 0 22px; } figcaption { font-weight: 600; margin-bottom: 4px; }
.swatch { display: inline-block; width: 18px; height: 3px; vertical-align: middle; margin: 0 4px 0 10px; }
)CSS";

void table2(Page& page, const ReportInput& in, nlohmann::json& paper) {
  const nlohmann::json scen =
      in.comparison.contains("scenarios") ? in.comparison["scenarios"] : nlohmann::json::object();
  page.html += "<section id=\"table2\"><h2>Table 2: RMSE of the angle error beside the paper</h2>\n"
               "<p class=\"note\">RMSE [deg] of eq. 23 over N = 4000 samples (20 s at 200 Hz). "
               "<b>ours</b>: this simulation";
  const int seeds = seeds_of(in.comparison);
  if (seeds > 1) page.html += ", the mean over " + std::to_string(seeds) + " seeds per cell";
  page.html += "; <i>paper</i> (shaded, italic): the paper's Table 2, measured on the real vehicle. "
               "&ndash;: not in the paper.</p>\n<table class=\"table2\"><thead><tr>" +
               th("scenario", "row");
  for (const auto& c : in.controllers) page.html += "<th colspan=\"2\">" + escape(c) + "</th>";
  page.html += "</tr><tr><th></th>";
  for (std::size_t j = 0; j < in.controllers.size(); ++j) page.html += th("ours") + th("paper");
  page.html += "</tr></thead><tbody>\n";
  for (const auto& s : in.scenarios) {
    if (rides(in, s)) continue; // the riding section has them
    page.html += "<tr><td class=\"row\">" + escape(s) + "</td>";
    for (const auto& c : in.controllers) {
      const auto& m = scen.contains(s) && scen[s].contains(c) ? scen[s][c] : nlohmann::json();
      page.html += cell(s, c, "rmse_deg", fixed(num_at(m, "rmse_deg"), 4));
      std::optional<double> p;
      try {
        p = sim::paper_rmse_deg(s, sim::parse_controller(c).kind);
      } catch (const std::exception&) {
        p = std::nullopt; // a controller the paper does not know
      }
      paper[s][c] = p ? nlohmann::json(*p) : nlohmann::json(nullptr);
      page.html += cell(s, c, "paper_rmse_deg", p ? fixed(*p, 4) : "", "num paper");
    }
    page.html += "</tr>\n";
  }
  page.html += "</tbody></table>\n";

  page.html +=
      "<h3>Every run: fell, settling, peak, final position error, RMS duty</h3>\n"
      "<p class=\"note\">settling: from then on |&theta; &minus; &theta;<sub>ref</sub>| &le; 1&deg; "
      "(&ndash;: never, or it fell); final y error: target &minus; y at the end; saturated: time with "
      "|duty command| &ge; 1 or the current limit active.";
  if (seeds > 1) page.html += " Means over the seeds; fell: in any of them.";
  page.html += "</p>\n<table class=\"metrics\"><thead><tr>" + th("scenario", "row") +
               th("controller", "row") + th("RMSE [deg]") + th("fell") + th("settling [s]") +
               th("peak |θ| [deg]") + th("final y error [m]") + th("RMS duty [-]") + th("saturated [s]") +
               th("supervisor fault", "row") + "</tr></thead><tbody>\n";
  for (const auto& s : in.scenarios)
    for (std::size_t j = 0; j < in.controllers.size() && !rides(in, s); ++j) {
      const auto& c = in.controllers[j];
      const auto& m = scen.contains(s) && scen[s].contains(c) ? scen[s][c] : nlohmann::json();
      const bool fell = bool_at(m, "fell");
      const std::string cls = std::string(fell ? "fell" : "") + (j == 0 ? " first" : "");
      page.html += "<tr class=\"" + cls + "\"><td class=\"row\">" + (j == 0 ? escape(s) : "") +
                   "</td><td class=\"row\">" + escape(c) + "</td>";
      for (const char* key : {"rmse_deg", "fell", "settling_s", "peak_theta_deg", "final_y_error_m",
                              "rms_duty", "saturated_s"}) {
        if (std::string(key) == "fell") {
          page.html += cell(s, c, key, fell ? "FELL" : "no", fell ? "fell" : "num");
          continue;
        }
        page.html += cell(s, c, key, fixed(num_at(m, key), decimals_of(key)));
      }
      page.html += cell(s, c, "fault", str_at(m, "fault", "none"), "row");
      page.html += "</tr>\n";
    }
  page.html += "</tbody></table></section>\n";
}

Series time_series(const std::string& name, const std::string& color, const std::vector<sim::Sample>& samples,
                   double sim::Sample::*field) {
  Series s{name, color, "", name == "amlfc" ? 1.8 : 1.2, {}, {}, false, true};
  for (const auto& row : samples) {
    s.x.push_back(row.t_s);
    s.y.push_back(row.*field);
  }
  return s;
}

/// theta_ref, which the RMSE is measured against: each controller's own (its outer loop and
/// pushback follow its run), dotted in its colour.
void add_theta_ref(Plot& p, const ReportInput& in, std::size_t scenario,
                   const std::vector<std::size_t>& order) {
  for (auto j : order) {
    if (j >= in.samples[scenario].size()) continue;
    auto ref = time_series("θ_ref " + in.controllers[j], color_of(in.controllers[j]), in.samples[scenario][j],
                           &sim::Sample::ref_deg);
    ref.dash = "2 3";
    ref.width_px = 1.0;
    ref.in_legend = false;
    p.references.push_back(ref);
  }
  p.legend.push_back({"θ_ref (dotted, each controller's)", "#555", "2 3"});
}

void runs(Page& page, const ReportInput& in) {
  page.html +=
      "<section id=\"runs\"><h2>The runs: angle, angular velocity, position and velocity "
      "(the paper's Fig. 13&ndash;17)</h2>\n<p class=\"note\">Every controller on the same scenario, "
      "seed, sensors, drive and outer loop";
  if (seeds_of(in.comparison) > 1) page.html += " (the first seed's run)";
  page.html +=
      ". Each line keeps the smallest and the largest value of every 1/400 of the run, so no peak is "
      "lost. A run that fell stops there. Dashed grey: the position target; dotted: each controller's "
      "&theta;<sub>ref</sub>, which the RMSE is measured against. A line that spans over 4 times the "
      "median controller's range (a limit cycle) does not set the axis: it is clipped, and the legend "
      "names it.</p>\n";
  const auto order = draw_order(in.controllers);
  struct Panel {
    const char* key;
    const char* title;
    const char* y_label;
    double sim::Sample::*field;
  };
  const Panel panels[] = {{"theta", "angle θ", "θ [deg]", &sim::Sample::theta_deg},
                          {"rate", "angular velocity θ'", "θ' [deg/s]", &sim::Sample::rate_dps},
                          {"y", "position y", "y [m]", &sim::Sample::y_m},
                          {"v", "velocity y'", "y' [m/s]", &sim::Sample::v_mps}};
  for (std::size_t i = 0; i < in.scenarios.size(); ++i) {
    if (i >= in.samples.size()) break;
    const auto& s = in.scenarios[i];
    if (rides(in, s)) continue;
    page.html += "<figure class=\"scenario\" id=\"run-" + escape(s) + "\"><figcaption>" + escape(s) +
                 escape(figures_of(s)) + "</figcaption><div class=\"panels\">\n";
    for (const auto& panel : panels) {
      Plot p;
      p.max_points = kRunPoints;
      p.id = "run-" + s + "-" + panel.key;
      p.title = s + ": " + panel.title;
      p.x_label = "time [s]";
      p.y_label = panel.y_label;
      p.robust_y = true; // one controller's limit cycle does not flatten the others' lines
      for (auto j : order)
        if (j < in.samples[i].size())
          p.series.push_back(
              time_series(in.controllers[j], color_of(in.controllers[j]), in.samples[i][j], panel.field));
      if (std::string(panel.key) == "theta") add_theta_ref(p, in, i, order);
      if (std::string(panel.key) == "y" && !in.samples[i].empty() && !in.samples[i][0].empty()) {
        auto ref = time_series("y target", "#888", in.samples[i][0], &sim::Sample::y_target_m);
        ref.dash = "5 4";
        ref.width_px = 1.2;
        p.references.push_back(ref);
      }
      page.add(p);
    }
    page.html += "</div></figure>\n";
  }
  page.html += "</section>\n";
}

void sweep(Page& page, const ReportInput& in) {
  if (!in.sweep.is_object() || !in.sweep.contains("cells")) return;
  const auto& cells = in.sweep["cells"];
  // Controllers in page order that the sweep has, then any others it has.
  std::vector<std::string> ctl;
  std::set<std::string> seen;
  auto add_ctl = [&](const std::string& c) {
    if (seen.insert(c).second) ctl.push_back(c);
  };
  for (const auto& c : in.controllers)
    for (const auto& cellj : cells)
      if (cellj["controllers"].contains(c)) {
        add_ctl(c);
        break;
      }
  for (const auto& cellj : cells)
    for (const auto& [c, v] : cellj["controllers"].items()) add_ctl(c);
  std::vector<std::string> scen;
  std::vector<double> heights;
  for (const auto& c : cells) {
    const auto s = c["scenario"].get<std::string>();
    if (std::find(scen.begin(), scen.end(), s) == scen.end()) scen.push_back(s);
    const double h = c["rider_com_height_m"].get<double>();
    if (std::none_of(heights.begin(), heights.end(), [&](double x) { return std::abs(x - h) < 1e-9; }))
      heights.push_back(h);
  }
  std::sort(heights.begin(), heights.end());
  bool any_fell = false;
  for (const auto& c : cells)
    for (const auto& [name, m] : c["controllers"].items()) any_fell = any_fell || bool_at(m, "fell");
  page.html +=
      "<section id=\"sweep\"><h2>Rider robustness sweep</h2>\n<p class=\"note\">Every controller "
      "with riders of 50 to 150 kg whose centre of mass is 20 % lower, nominal or 20 % higher ("
      "LQR keeps its design for the nominal 100 kg rider). RMSE [deg] per run, on a log axis; " +
      std::string(any_fell ? "a cross in the strip above a chart: that controller fell there, and its line "
                             "has a gap."
                           : "no controller fell in any of them.") +
      "</p>\n"
      "<table class=\"sweep\"><thead><tr>" +
      th("controller", "row") + th("falls") + th("mean RMSE [deg] (upright runs)") + th("worst RMSE [deg]") +
      "</tr></thead><tbody>\n";
  const auto& summary = in.sweep.contains("summary") ? in.sweep["summary"] : nlohmann::json::object();
  for (const auto& c : ctl) {
    const auto& m = summary.contains(c) ? summary[c] : nlohmann::json::object();
    const double falls_n = num_at(m, "falls");
    const int falls = std::isfinite(falls_n) ? static_cast<int>(falls_n) : 0;
    page.html += std::string("<tr") + (falls > 0 ? " class=\"fell\"" : "") + "><td class=\"row\">" +
                 escape(c) + "</td>" + cell("sweep", c, "falls", std::to_string(falls)) +
                 cell("sweep", c, "mean_rmse_deg", fixed(num_at(m, "mean_rmse_deg"), 4)) +
                 cell("sweep", c, "worst_rmse_deg", fixed(num_at(m, "worst_rmse_deg"), 4)) + "</tr>\n";
  }
  page.html += "</tbody></table>\n";
  std::vector<std::size_t> order;
  for (std::size_t j = 0; j < ctl.size(); ++j)
    if (ctl[j] != "amlfc") order.push_back(j);
  for (std::size_t j = 0; j < ctl.size(); ++j)
    if (ctl[j] == "amlfc") order.push_back(j);
  for (const auto& s : scen) {
    page.html += "<figure class=\"sweep\" id=\"sweep-" + escape(s) + "\"><figcaption>" + escape(s) +
                 "</figcaption><div class=\"panels\">\n";
    for (double h : heights) {
      char title[96], id[64];
      std::snprintf(title, sizeof title, "%s: rider COM height %.2f m", s.c_str(), h);
      std::snprintf(id, sizeof id, "-h%.0fcm", h * 100);
      Plot p;
      p.id = "sweep-" + s + id;
      p.title = title;
      p.x_label = "rider mass [kg]";
      p.y_label = "RMSE [deg], log scale";
      p.log_y = true; // the controllers' RMSE lie a decade apart: linear, the best overlap at 0
      p.width_px = 380;
      p.height_px = 320;
      p.fall_strip = any_fell; // the same plot area in every chart of the sweep
      for (auto j : order) {
        Series ser{ctl[j], color_of(ctl[j]), "", ctl[j] == "amlfc" ? 1.8 : 1.2, {}, {}, true, true};
        for (const auto& c : cells) {
          if (c["scenario"] != s || std::abs(c["rider_com_height_m"].get<double>() - h) > 1e-9) continue;
          const double mass = c["rider_mass_kg"].get<double>();
          const auto& m = c["controllers"].contains(ctl[j]) ? c["controllers"][ctl[j]] : nlohmann::json();
          const bool fell = bool_at(m, "fell");
          ser.x.push_back(mass);
          ser.y.push_back(fell ? kNaN : num_at(m, "rmse_deg"));
          if (fell) p.falls.push_back({p.series.size(), mass});
        }
        p.series.push_back(std::move(ser));
      }
      if (!p.series.empty() && !p.series[0].x.empty()) {
        p.fixed_x = true;
        const auto [lo, hi] = std::minmax_element(p.series[0].x.begin(), p.series[0].x.end());
        p.x_lo = *lo - 10;
        p.x_hi = *hi + 10;
      }
      page.add(p);
    }
    page.html += "</div></figure>\n";
  }
  page.html += "</section>\n";
}

/// JSON that is safe inside <script>: '<', '>' and '&' only occur in strings, where \u escapes
/// mean the same.
std::string script_safe(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (char c : json) {
    if (c == '<')
      out += "\\u003c";
    else if (c == '>')
      out += "\\u003e";
    else if (c == '&')
      out += "\\u0026";
    else
      out += c;
  }
  return out;
}

} // namespace

int decimals_of(const std::string& metric) {
  if (metric == "rmse_deg" || metric == "paper_rmse_deg" || metric == "mean_rmse_deg" ||
      metric == "worst_rmse_deg")
    return 4;
  if (metric == "final_y_error_m" || metric == "rms_duty") return 3;
  for (const auto& [key, decimals] : ride_decimals())
    if (metric == key) return decimals;
  return 2; // settling_s, peak_theta_deg, saturated_s
}

ReportInput from_comparison(const sim::Comparison& c, const sim::RiderSweep* sw) {
  ReportInput in;
  in.scenarios = c.scenarios;
  for (const auto& k : c.controllers) in.controllers.push_back(sim::to_string(k));
  in.comparison = nlohmann::json::parse(sim::comparison_json(c));
  for (const auto& s : c.scenarios) in.duty_lines[s] = duty_lines(sim::load_scenario(s)); // as compare ran it
  for (const auto& row : c.runs) {
    auto& out = in.samples.emplace_back();
    for (const auto& r : row) out.push_back(r.samples);
  }
  if (sw) in.sweep = nlohmann::json::parse(sim::rider_sweep_json(*sw));
  return in;
}

std::string render_html(const ReportInput& in) {
  Page page;
  nlohmann::json paper = nlohmann::json::object();
  const int seeds = seeds_of(in.comparison);
  page.html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
               "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
               "<title>amlfc report: AMLFC and the baselines in simulation</title>\n<style>" +
               std::string(kStyle) + "</style>\n</head>\n<body>\n";
  page.html +=
      "<header><h1>AMLFC and the baselines in simulation</h1>\n<p class=\"note\">" +
      std::to_string(in.scenarios.size()) + " scenarios &times; " + std::to_string(in.controllers.size()) +
      " controllers (" + escape([&] {
        std::string s;
        for (const auto& c : in.controllers) s += (s.empty() ? "" : ", ") + c;
        return s;
      }()) +
      "), " + std::to_string(seeds) + (seeds == 1 ? " seed" : " seeds") +
      " per cell. Source: " + escape(in.source) +
      ". Made by <code>amlfc report</code> (amlfc " AMLFC_VERSION
      "); the numbers of this page are also in its "
      "<code>&lt;script id=\"data\"&gt;</code> block.</p>\n"
      "<nav><a href=\"#table2\">Table 2</a><a href=\"#runs\">runs</a><a href=\"#adaptation\">AMLFC's "
      "adaptation</a>" +
      std::string(
          std::any_of(in.scenarios.begin(), in.scenarios.end(), [&](const auto& n) { return rides(in, n); })
              ? "<a href=\"#riding\">riding</a>"
              : "") +
      "<a href=\"#sweep\">rider sweep</a>" +
      std::string(in.ride_log.is_object() ? "<a href=\"#log\">ride log</a>" : "") + "</nav></header>\n";
  table2(page, in, paper);
  runs(page, in);
  adaptation(page, in);
  riding(page, in);
  sweep(page, in);
  ride_log(page, in);
  nlohmann::json decimals = nlohmann::json::object();
  for (const char* k : {"rmse_deg", "paper_rmse_deg", "settling_s", "peak_theta_deg", "final_y_error_m",
                        "rms_duty", "saturated_s", "mean_rmse_deg", "worst_rmse_deg"})
    decimals[k] = decimals_of(k);
  for (const auto& [key, d] : ride_decimals()) decimals[key] = d;
  const nlohmann::json data = {{"generator", "amlfc " AMLFC_VERSION " report"},
                               {"source", in.source},
                               {"seeds", seeds},
                               {"scenarios", in.scenarios},
                               {"controllers", in.controllers},
                               {"comparison", in.comparison},
                               {"paper", paper},
                               {"decimals", decimals},
                               {"sweep", in.sweep},
                               {"log", in.ride_log},
                               {"plots", page.plots}};
  page.html += "<script type=\"application/json\" id=\"data\">" + script_safe(data.dump()) +
               "</script>\n</body>\n</html>\n";
  return page.html;
}

} // namespace amlfc::report
