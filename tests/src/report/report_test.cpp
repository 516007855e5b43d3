// SPDX-License-Identifier: Apache-2.0
#include "report/report.hpp"
#include "report/svg.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>

namespace amlfc::report {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

nlohmann::json data_block(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"data\">";
  const auto a = html.find(open);
  EXPECT_NE(a, std::string::npos);
  const auto b = html.find("</script>", a);
  return nlohmann::json::parse(html.substr(a + open.size(), b - a - open.size()));
}

/// A comparison without simulating: two scenarios, two controllers, synthetic samples.
ReportInput synthetic(const std::string& scenario_name = "balance") {
  ReportInput in;
  in.scenarios = {scenario_name, "move_forward"};
  in.controllers = {"amlfc", "pid"};
  in.comparison = nlohmann::json::parse(R"({"seeds": 1, "scenarios": {)"
                                        R"("move_forward": {"amlfc": {"rmse_deg": 0.21364, "fell": false,
                                            "settling_s": 0, "peak_theta_deg": 1.09, "final_y_error_m": 0.038,
                                            "rms_duty": 0.035, "saturated_s": 0, "fault": "none"},
                                          "pid": {"rmse_deg": 0.571, "fell": true, "settling_s": null,
                                            "peak_theta_deg": 45.2, "final_y_error_m": -0.0004,
                                            "rms_duty": 0.88, "saturated_s": 17.32, "fault": "none"}}}})");
  in.comparison["scenarios"][scenario_name] = in.comparison["scenarios"]["move_forward"];
  for (std::size_t i = 0; i < 2; ++i) {
    auto& row = in.samples.emplace_back();
    for (std::size_t j = 0; j < 2; ++j) {
      auto& s = row.emplace_back();
      for (int n = 0; n <= 4000; ++n) {
        sim::Sample x{};
        x.t_s = n * 0.005;
        x.theta_deg = std::sin(n * 0.01) * (1 + static_cast<double>(j));
        x.rate_dps = std::cos(n * 0.01) * 2;
        x.y_m = n / 4000.0;
        x.v_mps = 0.05;
        x.y_target_m = std::min(1.0, n / 1600.0);
        for (int k = 0; k < 5; ++k) {
          x.e_mean[k] = -5 + 2.5 * k + (n > 2000 ? 0.3 : 0);
          x.e_width[k] = 1.5;
          x.de_mean[k] = -20 + 10 * k;
          x.de_width[k] = 6 - (n > 3000 ? 1 : 0);
        }
        x.beta_m = 0.2;
        x.beta_v = 0.1;
        s.push_back(x);
      }
      if (j == 1) s.back().theta_deg = kNaN; // it fell: the last angle is not a number
    }
  }
  in.sweep = nlohmann::json::parse(R"({"cells": [
      {"scenario": "balance", "rider_mass_kg": 50, "rider_com_height_m": 0.9,
       "controllers": {"amlfc": {"rmse_deg": 0.3, "fell": false}, "pid": {"rmse_deg": 9, "fell": true}}},
      {"scenario": "balance", "rider_mass_kg": 100, "rider_com_height_m": 0.9,
       "controllers": {"amlfc": {"rmse_deg": 0.25, "fell": false}, "pid": {"rmse_deg": 1.1, "fell": false}}}],
      "summary": {"amlfc": {"falls": 0, "mean_rmse_deg": 0.275, "worst_rmse_deg": 0.3},
                  "pid": {"falls": 1, "mean_rmse_deg": 1.1, "worst_rmse_deg": 1.1}}})");
  return in;
}

TEST(Report, IsOneSelfContainedPageWithNothingToFetch) {
  const std::string html = render_html(synthetic());
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("@import"), std::string::npos);
  EXPECT_EQ(html.find("<img"), std::string::npos);
  // The only URL is the SVG namespace, which names and fetches nothing.
  EXPECT_EQ(count(html, "http"), count(html, "xmlns=\"http://www.w3.org/2000/svg\""));
  EXPECT_EQ(count(html, "<script"), 1u); // the data block, no code
}

TEST(Report, EveryTableCellEqualsTheJsonBlock) {
  const std::string html = render_html(synthetic());
  const auto data = data_block(html);
  const std::regex cell_re("<td class=\"[^\"]*\" data-scenario=\"([^\"]*)\" data-controller=\"([^\"]*)\" "
                           "data-key=\"([^\"]*)\">([^<]*)</td>");
  int cells = 0, paper = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), cell_re); it != std::sregex_iterator();
       ++it) {
    const std::string s = (*it)[1], c = (*it)[2], key = (*it)[3], text = (*it)[4];
    ++cells;
    nlohmann::json want;
    if (s == "sweep")
      want = key == "falls" ? data["sweep"]["summary"][c]["falls"] : data["sweep"]["summary"][c][key];
    else if (key == "paper_rmse_deg") {
      want = data["paper"][s][c];
      ++paper;
    } else
      want = data["comparison"]["scenarios"][s][c][key];
    if (key == "fell") {
      EXPECT_EQ(text, want.get<bool>() ? "FELL" : "no");
    } else if (key == "fault") {
      EXPECT_EQ(text, want.get<std::string>());
    } else if (want.is_null()) {
      EXPECT_EQ(text, "&ndash;") << s << " " << c << " " << key;
    } else if (key == "falls") {
      EXPECT_EQ(text, std::to_string(want.get<int>()));
    } else {
      const int d = data["decimals"][key];
      EXPECT_EQ(text, fixed(want.get<double>(), d)) << s << " " << c << " " << key;
    }
  }
  EXPECT_EQ(cells, 2 * 2 * 2 + 2 * 2 * 8 + 2 * 3); // Table 2, the metrics, the sweep summary
  EXPECT_EQ(paper, 4);
  EXPECT_EQ(data["paper"]["balance"]["amlfc"], 0.5863); // the paper's Table 2, marked
  EXPECT_EQ(data["paper"]["balance"]["pid"], 1.6490);
  EXPECT_NE(html.find("data-key=\"paper_rmse_deg\">0.5863</td>"), std::string::npos);
  EXPECT_NE(html.find("class=\"num paper\""), std::string::npos);
  EXPECT_TRUE(data["paper"]["move_forward"]["amlfc"] == 0.9129);
}

TEST(Report, EveryPlotIsInTheJsonWithItsSeries) {
  const std::string html = render_html(synthetic());
  const auto data = data_block(html);
  // 2 scenarios x 4 panels, 2 x 7 adaptation charts, 1 sweep scenario x 1 height.
  EXPECT_EQ(data["plots"].size(), 2u * 4 + 2 * 7 + 1);
  EXPECT_EQ(count(html, "<svg class=\"plot\""), data["plots"].size());
  std::size_t paths = 0;
  for (const auto& p : data["plots"]) {
    const std::string id = p["id"];
    EXPECT_NE(
        html.find("data-plot=\"" + id + "\" data-series=\"" + std::to_string(p["series"].size()) + "\""),
        std::string::npos)
        << id;
    paths += p["series"].size();
  }
  EXPECT_EQ(count(html, "<path class=\"series\""), paths);
  // Runs: both controllers; the sets of E and DE: five before and five after.
  EXPECT_EQ(data["plots"][0]["id"], "run-balance-theta");
  EXPECT_EQ(data["plots"][0]["series"].size(), 2u);
  EXPECT_EQ(data["plots"][0]["series"][1]["name"], "amlfc"); // drawn last, on top
  EXPECT_EQ(data["plots"][8]["id"], "mf-balance-e");
  EXPECT_EQ(data["plots"][8]["series"].size(), 10u);
  // The sweep marks pid's fall at 50 kg and leaves its line out there.
  const auto& sw = data["plots"].back();
  EXPECT_EQ(sw["falls"].size(), 1u);
  EXPECT_EQ(sw["falls"][0]["x"], 50);
  EXPECT_TRUE(sw["series"][0]["y"][0].is_null());
  EXPECT_EQ(count(html, "<path class=\"fell\""), 1u);
}

TEST(Report, NoNumberOnThePageIsNan) {
  const std::string html = render_html(synthetic());
  const auto end_of_markup = html.find("<script type=\"application/json\"");
  const std::string markup = html.substr(0, end_of_markup);
  EXPECT_EQ(markup.find("nan"), std::string::npos);
  EXPECT_EQ(markup.find("inf\""), std::string::npos);
  EXPECT_EQ(html.find("NaN"), std::string::npos); // JSON has null, never NaN
}

TEST(Report, NamesCannotBreakOutOfTheMarkupOrTheDataBlock) {
  const std::string evil = "</script><script>alert(1)</script>&\"";
  const std::string html = render_html(synthetic(evil));
  EXPECT_EQ(count(html, "</script>"), 1u);
  EXPECT_EQ(count(html, "<script"), 1u);
  const auto data = data_block(html);
  EXPECT_EQ(data["scenarios"][0], evil);
  EXPECT_TRUE(data["comparison"]["scenarios"].contains(evil));
}

TEST(Report, SameInputSameBytesAndADecimatedSize) {
  const auto in = synthetic();
  const std::string a = render_html(in), b = render_html(in);
  EXPECT_EQ(a, b);
  // 2 x 2 runs of 4001 samples in 8 panels plus the adaptation: well under 1 MB.
  EXPECT_LT(a.size(), 1'000'000u);
}

/// A ride scenario of two controllers whose needed duty sits at `amlfc_duty` and `pid_duty`.
ReportInput ride(double amlfc_duty, double pid_duty) {
  ReportInput in;
  in.scenarios = {"ride/test"};
  in.controllers = {"amlfc", "pid"};
  in.comparison = nlohmann::json::parse(R"({"seeds": 1, "scenarios": {"ride/test": {
      "amlfc": {"rmse_deg": 0.2, "fell": false, "max_speed_kmh": 20, "fall_cause": "none"},
      "pid": {"rmse_deg": 0.3, "fell": false, "max_speed_kmh": 20, "fall_cause": "none"}}}})");
  auto& row = in.samples.emplace_back();
  for (double duty : {amlfc_duty, pid_duty}) {
    auto& run = row.emplace_back();
    for (int n = 0; n <= 400; ++n) {
      sim::Sample x{};
      x.t_s = n * 0.005;
      x.duty_needed = duty;
      x.speed_kmh = n * 0.05;
      run.push_back(x);
    }
  }
  return in;
}

/// The SVG of one chart and the first point ("x,y") of its path named `name`.
std::string first_point(const std::string& html, const std::string& plot, const std::string& name) {
  const auto a = html.find("data-plot=\"" + plot + "\"");
  EXPECT_NE(a, std::string::npos) << plot;
  const std::string svg = html.substr(a, html.find("</svg>", a) - a);
  const auto p = svg.find("data-name=\"" + name + "\"");
  if (p == std::string::npos) return "no path " + name;
  const auto d = svg.find(" d=\"M", p) + 5;
  return svg.substr(d, svg.find_first_of(" \"", d) - d);
}

TEST(Report, TheDutyPanelDrawsTheScenariosPushbackDutyAndDutyLimit) {
  // Duties other than the defaults (0.8 and 0.95): the lines must sit where a run at those duties does.
  auto in = ride(0.7, 0.9);
  in.duty_lines["ride/test"] = {0.7, 0.9};
  const std::string html = render_html(in);
  const std::string plot = "ride-ride/test-duty";
  EXPECT_EQ(first_point(html, plot, "pushback duty 0.7"), first_point(html, plot, "amlfc"));
  EXPECT_EQ(first_point(html, plot, "d_max 0.9"), first_point(html, plot, "pid"));
  EXPECT_NE(first_point(html, plot, "amlfc"), first_point(html, plot, "pid"));
}

TEST(Report, ARideWhoseScenarioIsUnknownDrawsNoDutyLines) {
  const std::string html = render_html(ride(0.7, 0.9));
  EXPECT_NE(html.find("data-plot=\"ride-ride/test-duty\""), std::string::npos);
  EXPECT_EQ(count(html, "<path class=\"ref\" data-name=\"pushback duty"), 0u);
  EXPECT_EQ(count(html, "<path class=\"ref\" data-name=\"d_max"), 0u);
}

/// The <svg> element of chart `plot`.
std::string svg_of(const std::string& html, const std::string& plot) {
  const auto a = html.rfind("<svg", html.find("data-plot=\"" + plot + "\""));
  EXPECT_NE(a, std::string::npos) << plot;
  return html.substr(a, html.find("</svg>", a) - a);
}

/// A number attribute of the <svg> element.
double attr_of(const std::string& svg, const std::string& name) {
  const auto a = svg.find(name + "=\"");
  EXPECT_NE(a, std::string::npos) << name;
  return std::stod(svg.substr(a + name.size() + 2));
}

std::string text_attr(const std::string& svg, const std::string& name) {
  const auto a = svg.find(name + "=\"") + name.size() + 2;
  return svg.substr(a, svg.find('"', a) - a);
}

TEST(Report, TheRideTableScrollsInsideThePageInsteadOfBeingCut) {
  const std::string html = render_html(ride(0.7, 0.9));
  EXPECT_NE(html.find("<div class=\"wide\"><table class=\"metrics ride\">"), std::string::npos);
  EXPECT_NE(html.find(".wide { max-width: 100%; overflow-x: auto; }"), std::string::npos);
  // Every column is still there, the last one included.
  const auto table = html.substr(html.find("<table class=\"metrics ride\">"));
  EXPECT_NE(table.substr(0, table.find("</table>")).find("data-key=\"soc_end\""), std::string::npos);
}

TEST(Report, TheAngleChartsDrawEachControllersThetaRef) {
  auto in = synthetic();
  for (auto& run : in.samples[0])
    for (auto& x : run) x.ref_deg = 0.5 * std::sin(x.t_s);  // a reference that moves
  for (auto& x : in.samples[0][0]) x.theta_deg = x.ref_deg; // amlfc tracks it exactly
  const std::string html = render_html(in);
  const std::string svg = svg_of(html, "run-balance-theta");
  EXPECT_EQ(count(svg, "<path class=\"ref\" data-name=\"θ_ref amlfc\""), 1u);
  EXPECT_EQ(count(svg, "<path class=\"ref\" data-name=\"θ_ref pid\""), 1u);
  EXPECT_EQ(first_point(html, "run-balance-theta", "θ_ref amlfc"),
            first_point(html, "run-balance-theta", "amlfc"));
  EXPECT_NE(svg.find("θ_ref (dotted"), std::string::npos); // in the legend
  // The other panels have none.
  EXPECT_EQ(count(svg_of(html, "run-balance-rate"), "θ_ref"), 0u);
}

TEST(Report, TheRidesPitchChartDrawsThetaRef) {
  const std::string html = render_html(ride(0.7, 0.9));
  EXPECT_EQ(count(svg_of(html, "ride-ride/test-pitch"), "<path class=\"ref\" data-name=\"θ_ref "), 2u);
}

TEST(Report, ALimitCycleDoesNotSetTheAxisOfTheOtherControllers) {
  auto in = synthetic();
  in.controllers = {"amlfc", "fuzzy", "pid"};
  for (auto& row : in.samples) {
    row.push_back(row[1]);
    for (auto& x : row[1]) x.theta_deg = std::sin(x.t_s);      // fuzzy: within a degree
    for (auto& x : row[2]) x.theta_deg = 30 * std::sin(x.t_s); // pid: a 30 degree limit cycle
  }
  for (auto& [s, by] : in.comparison["scenarios"].items()) by["fuzzy"] = by["amlfc"];
  const std::string svg = svg_of(render_html(in), "run-balance-theta");
  EXPECT_EQ(text_attr(svg, "data-clipped"), "pid");
  EXPECT_LE(attr_of(svg, "data-y-hi"), 2.5); // the others' range, not pid's
  EXPECT_GE(attr_of(svg, "data-y-lo"), -2.5);
  EXPECT_NE(svg.find("pid: beyond the axis, clipped"), std::string::npos);
  // With lines of like ranges, every one sets the axis.
  const std::string plain = svg_of(render_html(synthetic()), "run-balance-theta");
  EXPECT_EQ(text_attr(plain, "data-clipped"), "");
}

TEST(Report, TheRiderSweepChartsHaveALogAxis) {
  const std::string svg = svg_of(render_html(synthetic()), "sweep-balance-h90cm");
  EXPECT_EQ(text_attr(svg, "data-y-scale"), "log10");
  // RMSE 0.25 ... 9 deg: the decades 0.1 to 10.
  EXPECT_EQ(attr_of(svg, "data-y-lo"), -1.0);
  EXPECT_EQ(attr_of(svg, "data-y-hi"), 1.0);
  for (const char* tick : {">0.1</text>", ">1</text>", ">10</text>"})
    EXPECT_NE(svg.find(tick), std::string::npos);
  EXPECT_EQ(text_attr(svg_of(render_html(synthetic()), "run-balance-theta"), "data-y-scale"), "linear");
}

TEST(Report, AComparisonsRideDrawsTheDutyLinesOfItsScenarioFile) {
  // A ride whose supervisor and drive differ from the defaults (0.8, 0.95).
  const auto path = std::filesystem::temp_directory_path() / "amlfc_report_duty_lines.toml";
  std::ofstream(path) << "[scenario]\nduration_s = 2\n[vehicle]\npreset = \"euc\"\n"
                         "[rider]\nspeed_profile = [[0, 0], [2, 10]]\n"
                         "[supervisor]\npushback_duty = 0.85\n[drive]\nduty_limit = 0.9\n";
  const auto c = sim::compare({path.string()}, {sim::ControllerKind::pid}, true);
  const auto in = from_comparison(c, nullptr);
  std::filesystem::remove(path);
  ASSERT_EQ(in.duty_lines.count(path.string()), 1u);
  EXPECT_EQ(in.duty_lines.at(path.string()).pushback_duty, 0.85);
  EXPECT_EQ(in.duty_lines.at(path.string()).duty_limit, 0.9);
  const std::string html = render_html(in);
  EXPECT_EQ(count(html, "<path class=\"ref\" data-name=\"pushback duty 0.85\""), 1u);
  EXPECT_EQ(count(html, "<path class=\"ref\" data-name=\"d_max 0.9\""), 1u);
}

TEST(Report, TheRideTableShowsEachRidesRippleAsComparesJsonHasIt) {
  auto in = ride(0.5, 0.5);
  in.comparison["scenarios"]["ride/test"]["amlfc"]["current_ripple_a"] = 3.256;
  in.comparison["scenarios"]["ride/test"]["pid"]["current_ripple_a"] = 72.6;
  in.comparison["scenarios"]["ride/test"]["pid"]["buzz_hz"] = 11.66;
  const std::string html = render_html(in);
  const std::string at = "data-scenario=\"ride/test\" data-controller=\"";
  EXPECT_NE(html.find(at + "amlfc\" data-key=\"current_ripple_a\">3.26</td>"), std::string::npos);
  EXPECT_NE(html.find(at + "pid\" data-key=\"current_ripple_a\">72.60</td>"), std::string::npos);
  EXPECT_NE(html.find(at + "pid\" data-key=\"buzz_hz\">11.7</td>"), std::string::npos);
  EXPECT_NE(html.find(at + "amlfc\" data-key=\"buzz_hz\">&ndash;</td>"), std::string::npos); // none given
}

TEST(Report, FromARealComparison) {
  const auto c = sim::compare({"balance"}, {sim::ControllerKind::amlfc, sim::ControllerKind::pid}, true);
  const auto in = from_comparison(c, nullptr);
  ASSERT_EQ(in.samples.size(), 1u);
  ASSERT_EQ(in.samples[0].size(), 2u);
  EXPECT_EQ(in.samples[0][0].size(), c.runs[0][0].samples.size());
  EXPECT_EQ(in.comparison, nlohmann::json::parse(sim::comparison_json(c)));
  const std::string html = render_html(in);
  const auto data = data_block(html);
  EXPECT_EQ(data["comparison"]["scenarios"]["balance"]["amlfc"]["rmse_deg"].get<double>(),
            c.mean[0][0].rmse_deg);
  EXPECT_TRUE(data["sweep"].is_null());
  EXPECT_EQ(html.find("id=\"sweep\""), std::string::npos);
  EXPECT_EQ(data["plots"].size(), 4u + 7);
}

/// A ride log's section data as the log layer writes it: two held-out rows, a margin at 63 %
/// charge with a limit the climb never reaches (null), a parameter without its value.
nlohmann::json synthetic_log() {
  return nlohmann::json::parse(R"({"file": "ride.csv", "vehicle": "the fit's vehicle",
    "summary": {"rows": 900, "duration_s": 180.0, "distance_m": 950.0},
    "fit": {"fitted_until_s": 126.0, "params": {
        "battery.r_int_ohm": {"identified": true, "value": 0.14382, "sd": 0.0031, "base": 0.15,
                              "unit": "ohm", "why": "voltage steps"},
        "road.crr": {"identified": false, "value": null, "sd": null, "base": 0.012, "unit": "-",
                     "why": "not told apart"}},
      "validation": {"from_s": 126.2, "to_s": 180.0, "soc": 0.63, "fell": false,
        "errors": {"current_a": {"rows": 269, "rms": 1.5612, "max": 6.2, "naive_rms": 3.51, "naive_max": 9.1}}}},
    "margin": {"pushback_duty": 0.8, "duty_limit": 0.95, "rows": []},
    "margin_at_log": {"pushback_duty": 0.8, "duty_limit": 0.95, "rows": [
        {"soc": 0.63, "ride": "steady", "pushback_kmh": 28.25, "limit_kmh": 33.5},
        {"soc": 0.63, "ride": "climb_10pct", "pushback_kmh": 21.0, "limit_kmh": null}]},
    "replay": {"t_s": [126.2, 126.4], "measured": {"current_a": [5, 6], "voltage_v": [80, 79.9],
      "power_w": [400, 479.4]}, "predicted": {"current_a": [5.5, 5.8], "voltage_v": [80.1, 80],
      "power_w": [440.55, 464]}},
    "duty": {"soc": 0.63, "speed_kmh": [0, 20, 40], "curves": {"steady": [0.05, 0.55, 1.1],
      "climb_10pct": [0.2, 0.75, null]}}})");
}

TEST(Report, TheRideLogSectionShowsTheFitTheReplayAndTheMarginOfItsJson) {
  ReportInput in = synthetic();
  EXPECT_EQ(render_html(in).find("<section id=\"log\">"), std::string::npos); // no log, no section
  in.ride_log = synthetic_log();
  const std::string html = render_html(in);
  ASSERT_NE(html.find("<section id=\"log\">"), std::string::npos);
  EXPECT_EQ(data_block(html)["log"], in.ride_log);
  EXPECT_NE(html.find("data-controller=\"current_a\" data-key=\"rms\">1.561</td>"), std::string::npos);
  EXPECT_NE(html.find("data-controller=\"battery.r_int_ohm\" data-key=\"value\">0.1438</td>"),
            std::string::npos);
  EXPECT_NE(html.find("data-controller=\"0.6300 steady\" data-key=\"limit_kmh\">33.5</td>"),
            std::string::npos);
  // What the log does not give is a dash, never "nan".
  EXPECT_NE(html.find("data-controller=\"0.6300 climb_10pct\" data-key=\"limit_kmh\">&ndash;</td>"),
            std::string::npos);
  EXPECT_EQ(html.substr(0, html.find("<script type=\"application/json\"")).find("nan"), std::string::npos);
  std::size_t replay = 0;
  const auto data = data_block(html);
  for (const auto& p : data["plots"]) {
    const std::string id = p["id"];
    if (id.rfind("log-replay-", 0) == 0) {
      ++replay;
      EXPECT_EQ(p["series"].size(), 2u) << id;
    }
    if (id == "log-margin-duty") {
      // Each ride's curve, then its pushback and limit speeds as dots at the two duties.
      ASSERT_EQ(p["series"].size(), 4u);
      EXPECT_EQ(p["series"][1]["name"], "steady: pushback, limit");
      EXPECT_NEAR(p["series"][1]["x"][0].get<double>(), 28.25, 40.0 / 20000);
      EXPECT_NEAR(p["series"][1]["y"][1].get<double>(), 0.95, 0.01);
      EXPECT_TRUE(p["series"][2]["y"][2].is_null()); // past the pack's power: a gap
    }
  }
  EXPECT_EQ(replay, 3u);
}

} // namespace
} // namespace amlfc::report
