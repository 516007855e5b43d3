// SPDX-License-Identifier: Apache-2.0
// amlfc report: the comparison as one self-contained HTML page.
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "io/io.hpp"
#include "log/fit.hpp"
#include "log/replay.hpp"
#include "log/report_data.hpp"
#include "log/ride_log.hpp"
#include "report/load.hpp"
#include "report/report.hpp"
#include "sim/compare.hpp"
#include "sim/overlay.hpp"

namespace amlfc::app {
namespace {
// The page's default: the paper's scenarios and the rides that show the most (the page stays under
// 5 MB; `--scenarios paper,ride` adds the other three).
constexpr std::array<const char*, 5> kDefault = {"paper", "ride/cruise_25kmh", "ride/hill_10pct",
                                                 "ride/low_battery", "ride/overspeed_ignoring_pushback"};

struct LogOpts {
  std::string file, vehicle, columns;
  double rider_kg = std::nan("");
};

/// The ride-log section's data, as `amlfc log fit LOG --json` and `amlfc log margin VEHICLE --json`
/// compute it (their defaults: the base ride/cruise_25kmh, the LQG in the replay, 70 % fitted).
nlohmann::json log_section(const LogOpts& o) {
  const auto base = sim::load_scenario("ride/cruise_25kmh");
  const auto log = ridelog::read_log(o.file, ridelog::parse_column_map(o.columns));
  const auto sum = ridelog::summarise(log);
  ridelog::FitOptions fo;
  fo.rider_kg = o.rider_kg;
  const auto fit = ridelog::fit_log(log, sum, base, fo);
  if (!fit.identified_any())
    throw io::InputError(o.file, 0,
                         "the log identifies none of the twin's parameters (amlfc log fit says why)");
  auto fitted = base;
  sim::apply_overlay_text(fitted, ridelog::overlay_toml(fit, base), o.file);
  const auto val = ridelog::validate_fit(log, sum, fit, fitted, sim::parse_controller("lqg"));
  auto margin_vehicle = base;
  std::string name = "the fit's vehicle";
  if (o.vehicle.empty()) {
    margin_vehicle = fitted;
  } else {
    sim::apply_overlay(margin_vehicle, o.vehicle);
    name = o.vehicle;
  }
  return nlohmann::json::parse(ridelog::report_json(log, sum, fit, val, margin_vehicle, name));
}
} // namespace

void add_report_command(CLI::App& root) {
  struct Opts {
    std::string out = "report.html", from, scenarios, controllers = sim::controller_names(",");
    int seeds = 1;
    bool no_sweep = false;
  };
  auto o = std::make_shared<Opts>();
  auto lo = std::make_shared<LogOpts>();
  auto* cmd = root.add_subcommand(
      "report",
      "Write the comparison as one HTML page that needs no network: Table 2 beside the paper's numbers\n"
      "and every run's metrics; per scenario the angle [deg], angular velocity [deg/s], position [m] and\n"
      "velocity [m/s] of every controller over time [s]; AMLFC's fuzzy sets before and after adaptation\n"
      "and their means, widths and learning rates over time; the rider sweep (RMSE [deg], falls).");
  cmd->add_option("--out", o->out, "The page to write (- for standard output)")
      ->capture_default_str()
      ->type_name("FILE");
  auto* from =
      cmd->add_option("--from", o->from,
                      "Read a folder written by 'amlfc compare --out DIR' (comparison.json and the\n"
                      "CSV files; rider_sweep.json from 'amlfc compare --sweep rider --json' if present)\n"
                      "instead of simulating")
          ->type_name("DIR");
  auto* seeds =
      cmd->add_option("--seeds", o->seeds,
                      "Runs per cell: the tables show means over the scenario's seed and the next N-1;\n"
                      "the plots the first seed's run")
          ->check(CLI::Range(1, 1000))
          ->capture_default_str()
          ->type_name("N");
  auto* scen =
      cmd->add_option(
             "--scenarios", o->scenarios,
             "Comma-separated scenario names or files; the group paper is the five built-in paper scenarios, "
             "the group ride the ride scenarios (ride/NAME). Default: paper and four rides, " +
                 [] {
                   std::string d;
                   for (std::size_t k = 1; k < kDefault.size(); ++k)
                     d += (k > 1 ? ", " : "") + std::string(kDefault[k]);
                   return d;
                 }())
          ->type_name("LIST");
  auto* ctl = cmd->add_option("--controllers", o->controllers,
                              "Comma-separated: " + sim::controller_names() + ", or " + kFisHelp)
                  ->type_name("LIST")
                  ->capture_default_str();
  cmd->add_flag("--no-sweep", o->no_sweep,
                "Leave out the rider sweep (it runs every controller 30 more times)");
  auto* log =
      cmd->add_option("--log", lo->file,
                      "Add a ride log's section (docs/LOGS.md): the fit, the twin's held-out current,\n"
                      "voltage and power against the log's, the duty margin at the log's charge")
          ->type_name("LOG.csv");
  cmd->add_option("--log-vehicle", lo->vehicle,
                  "The vehicle overlay whose margin is shown (amlfc log fit --out's); default: the fit's")
      ->type_name("FILE")
      ->needs(log);
  cmd->add_option("--log-columns", lo->columns, "The log's columns, as for amlfc log import --columns")
      ->type_name("MAP")
      ->needs(log);
  cmd->add_option("--log-rider-kg", lo->rider_kg, "The rider's mass, as for amlfc log fit --rider-kg")
      ->check(CLI::Range(20.0, 250.0))
      ->needs(log);
  from->excludes(seeds)->excludes(scen)->excludes(ctl);
  cmd->callback([o, lo] {
    // The log first: a bad one stops the command before the comparison's minutes.
    const nlohmann::json ride_log = lo->file.empty() ? nlohmann::json() : log_section(*lo);
    report::ReportInput in;
    if (!o->from.empty()) {
      in = report::read_compare_dir(o->from);
      if (o->no_sweep) in.sweep = nullptr;
    } else {
      const auto scenarios = sim::expand_scenarios(
          o->scenarios.empty() ? std::vector<std::string>(kDefault.begin(), kDefault.end())
                               : split_list(o->scenarios));
      std::vector<sim::ControllerChoice> controllers;
      for (const auto& name : split_list(o->controllers)) controllers.push_back(sim::parse_controller(name));
      if (scenarios.empty() || controllers.empty())
        throw io::InputError("amlfc report", 0, "give at least one scenario and one controller");
      const auto c = sim::compare(scenarios, controllers, true, o->seeds);
      if (o->no_sweep) {
        in = report::from_comparison(c, nullptr);
      } else {
        const auto sw = sim::rider_sweep({"balance", "move_forward"}, controllers);
        in = report::from_comparison(c, &sw);
      }
    }
    in.ride_log = ride_log;
    const std::string html = report::render_html(in);
    io::write_atomic(o->out, html);
    if (o->out != "-")
      std::fprintf(stderr, "amlfc report: wrote %s (%.2f MB): %zu scenarios x %zu controllers%s\n",
                   o->out.c_str(), static_cast<double>(html.size()) / 1e6, in.scenarios.size(),
                   in.controllers.size(), in.sweep.is_null() ? ", no rider sweep" : ", rider sweep");
  });
}

} // namespace amlfc::app
