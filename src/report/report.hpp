// SPDX-License-Identifier: Apache-2.0
#pragma once
/// The comparison as one self-contained HTML page (docs/REPORT.md): Table 2 beside the paper's
/// numbers, every scenario's four panels (Fig. 13-17: angle, angular velocity, position,
/// velocity), AMLFC's sets before and after adaptation and their parameters over time, and the
/// rider sweep. Plots are inline SVG; the numbers the page shows are also in
/// <script type="application/json" id="data">. Pure: data in, HTML out.

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/compare.hpp"

namespace amlfc::report {

/// The duty panel's reference lines of a ride, from its scenario: the supervisor's pushback duty
/// and the current drive's duty limit d_max (docs/RIDING.md).
struct DutyLines {
  double pushback_duty = 0, duty_limit = 0;
};
DutyLines duty_lines(const sim::Scenario& s);

/// What the page shows, from a fresh comparison or from a `compare --out` folder.
struct ReportInput {
  std::vector<std::string> scenarios;   // in page order
  std::vector<std::string> controllers; // sim::to_string names, in page order
  nlohmann::json comparison;            // sim::comparison_json, parsed: the tables' numbers
  std::vector<std::vector<std::vector<sim::Sample>>> samples; // [scenario][controller]; may be empty
  nlohmann::json sweep;                        // sim::rider_sweep_json, parsed; null: no sweep section
  std::string source = "simulation";           // said on the page: "simulation" or the folder read
  std::map<std::string, DutyLines> duty_lines; // by scenario; one without them draws no lines
  nlohmann::json ride_log; // the log layer's ridelog::report_json, parsed; null: no ride-log section
};

/// From a comparison run with record = true, and the rider sweep if there is one.
ReportInput from_comparison(const sim::Comparison& c, const sim::RiderSweep* sweep);

/// Digits after the point of each metric in the tables (the JSON block carries them too).
int decimals_of(const std::string& metric);

/// The page. Deterministic: the same input gives the same bytes.
std::string render_html(const ReportInput& in);

} // namespace amlfc::report
