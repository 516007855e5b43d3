// SPDX-License-Identifier: Apache-2.0
#pragma once
/// What the report's sections share (report.cpp, adaptation.cpp, riding.cpp, ride_log.cpp): the page being
/// built, the controllers' colours and drawing order, table cells a test can find, tolerant JSON
/// getters.

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "report/report.hpp"
#include "report/svg.hpp"

namespace amlfc::report {

/// The HTML so far and the JSON of every chart on it.
struct Page {
  std::string html;
  nlohmann::json plots = nlohmann::json::array();
  void add(const Plot& p);
};

/// One colour per controller (Tableau 10), the same in every chart.
std::string color_of(const std::string& controller);
/// Baselines first, AMLFC last: drawn on top of the others.
std::vector<std::size_t> draw_order(const std::vector<std::string>& controllers);

// Tolerant getters: a value of the wrong type reads as missing (NaN, false, the default).
double num_at(const nlohmann::json& m, const char* key);
bool bool_at(const nlohmann::json& m, const char* key);
std::string str_at(const nlohmann::json& m, const char* key, const std::string& otherwise);
int seeds_of(const nlohmann::json& comparison);

std::string th(const std::string& text, const char* cls = nullptr);
/// A table cell that a test can find: data-scenario, data-controller, data-key.
std::string cell(const std::string& scenario, const std::string& controller, const std::string& key,
                 const std::string& text, const char* cls = "num");

/// AMLFC's adaptation: per scenario that does not ride, its sets of E and DE at the first and the
/// last sample, their means and widths over time, and the rates applied beside half their bound.
/// Nothing without an amlfc column.
void adaptation(Page& page, const ReportInput& in);

/// The riding table's numeric columns (JSON keys) and the digits each shows.
std::vector<std::pair<std::string, int>> ride_decimals();
/// A comparison cell of the scenario holds the ride metrics (docs/RIDING.md): it rides.
bool rides(const ReportInput& in, const std::string& scenario);
/// The riding section: the ride table and, per ride scenario, speed, duty with the pushback and
/// limit lines, pitch, lean, current and battery voltage over time. Nothing if no scenario rides.
void riding(Page& page, const ReportInput& in);
/// The ride-log section (docs/REPORT.md, "Ride log"): the fit, the held-out current, voltage and
/// power of the twin against the log's with their errors, the duty against speed at the log's
/// charge with the pushback and limit speeds, and the margin tables. Nothing without a log.
void ride_log(Page& page, const ReportInput& in);

} // namespace amlfc::report
