// SPDX-License-Identifier: Apache-2.0
// amlfc log: a ride log of a real wheel, read and checked (import), fitted into a vehicle overlay
// (fit), and the duty margin of a vehicle (margin). docs/LOGS.md.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "io/io.hpp"
#include "log/fit.hpp"
#include "log/margin.hpp"
#include "log/replay.hpp"
#include "log/ride_log.hpp"
#include "log/twin_log.hpp"
#include "sim/overlay.hpp"
#include "sim/runner.hpp"
#include "sim/scenario.hpp"

namespace amlfc::app {

namespace {

constexpr const char* kColumnsHelp =
    "Another app's columns: CHANNEL=HEADER[UNIT],... (time=Time[s], speed=Speed[mph], "
    "voltage=Voltage, current=Current[A], pwm=PWM[%], ...); WheelLog's by default";

void add_import(CLI::App* group) {
  struct Opts {
    std::string file, columns;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = group->add_subcommand(
      "import", "Read and check a ride log (WheelLog's CSV, or another app's with --columns) and summarise\n"
                "it: duration, distance, speed and voltage ranges, gaps, and which columns carry data,\n"
                "are empty or constant, or are derived from others (and so are no evidence).");
  cmd->add_option("LOG", o->file, "The log, a CSV file")->required();
  cmd->add_option("--columns", o->columns, kColumnsHelp)->type_name("MAP");
  cmd->add_flag("--json", o->json, "Print the summary as one JSON object");
  cmd->callback([o] {
    const auto map = ridelog::parse_column_map(o->columns);
    const auto s = ridelog::summarise(ridelog::read_log(o->file, map));
    std::printf("%s", o->json ? (ridelog::summary_json(s) + "\n").c_str() : ridelog::summary_text(s).c_str());
  });
}

void add_fit(CLI::App* group) {
  struct Opts {
    std::string file, columns, out, base = "ride/cruise_25kmh", controller = "lqg";
    std::vector<std::string> sets;
    double rider_kg = std::nan(""), share = 0.7;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = group->add_subcommand(
      "fit",
      "Fit the twin's vehicle to a ride log: the motor's speed per volt and resistance (where the\n"
      "duty and phase current are measured), the pack's cells, resistance and open-circuit curve, the\n"
      "rolling, drag and drive losses; each with its standard error, and what the log cannot identify.\n"
      "Validated on the held-out end of the log, replayed through the twin. Writes a vehicle overlay.");
  cmd->add_option("LOG", o->file, "The log, a CSV file")->required();
  cmd->add_option("--out", o->out, "The vehicle overlay to write (TOML; use it as --set @FILE)")
      ->type_name("FILE")
      ->required();
  cmd->add_option("--columns", o->columns, kColumnsHelp)->type_name("MAP");
  cmd->add_option("--rider-kg", o->rider_kg, "The rider's mass (the losses need the total mass)")
      ->check(CLI::Range(20.0, 250.0));
  cmd->add_option("--base", o->base, "The scenario whose vehicle is fitted and replayed")
      ->capture_default_str();
  cmd->add_option("--set", o->sets, "Override a key of the base, e.g. --set vehicle.wheel_radius_m=0.2")
      ->type_name("KEY=VALUE");
  cmd->add_option("--controller", o->controller, "The controller of the replay. " + controller_help())
      ->capture_default_str();
  cmd->add_option("--fit-share", o->share, "The share of the log fitted; the rest is held out")
      ->check(CLI::Range(0.2, 0.95))
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "Print the summary, fit and validation as one JSON object");
  cmd->callback([o] {
    const auto kind = sim::parse_controller(o->controller);
    auto base = sim::load_scenario(o->base);
    for (const auto& s : o->sets) sim::apply_override(base, s);
    const auto log = ridelog::read_log(o->file, ridelog::parse_column_map(o->columns));
    const auto sum = ridelog::summarise(log);
    ridelog::FitOptions fo;
    fo.rider_kg = o->rider_kg;
    fo.fit_share = o->share;
    const auto fit = ridelog::fit_log(log, sum, base, fo);
    if (!fit.identified_any())
      throw io::InputError(o->file, 0,
                           "the log identifies none of the twin's parameters (run amlfc log fit without "
                           "--json to see why for each); no overlay written");
    const std::string overlay = ridelog::overlay_toml(fit, base);
    auto vehicle = base;
    sim::apply_overlay_text(vehicle, overlay, o->out);
    const auto val = ridelog::validate_fit(log, sum, fit, vehicle, kind);
    io::write_atomic(o->out, overlay);
    if (o->json) {
      nlohmann::ordered_json j;
      j["summary"] = nlohmann::ordered_json::parse(ridelog::summary_json(sum));
      j["fit"] = nlohmann::ordered_json::parse(ridelog::fit_json(fit, val));
      j["overlay"] = o->out;
      std::printf("%s\n", j.dump().c_str());
    } else {
      std::printf("%s%s", ridelog::fit_text(fit).c_str(), ridelog::validation_text(val).c_str());
      std::printf("wrote %s (apply it with --set @%s)\n", o->out.c_str(), o->out.c_str());
    }
  });
}

void add_margin(CLI::App* group) {
  struct Opts {
    std::string vehicle, base = "ride/cruise_25kmh";
    std::vector<std::string> sets;
    std::vector<double> socs;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = group->add_subcommand(
      "margin", "The nosedive margin of a vehicle overlay (amlfc log fit's): for states of charge 100, 80,\n"
                "50, 30 and 10 %, the speed at which a steady ride, a 1 m/s^2 acceleration and a 10 % climb\n"
                "need the pushback duty and the drive's limit (PWM %), and the current at 25 km/h at which\n"
                "the limit is reached. From the drive's voltage headroom and the pack's sag, steady state.");
  cmd->add_option("VEHICLE", o->vehicle, "A vehicle overlay (TOML), e.g. from amlfc log fit --out")
      ->required();
  cmd->add_option("--base", o->base, "The scenario the overlay is applied to")->capture_default_str();
  cmd->add_option("--set", o->sets, "Override a key after the overlay")->type_name("KEY=VALUE");
  cmd->add_option("--soc", o->socs,
                  "The states of charge of the table (0..1, comma-separated; amlfc log fit --json's\n"
                  "validation.soc is the log's); default 1, 0.8, 0.5, 0.3, 0.1")
      ->delimiter(',')
      ->check(CLI::Range(0.0, 1.0))
      ->type_name("LIST");
  cmd->add_flag("--json", o->json, "Print the table as one JSON object");
  cmd->callback([o] {
    auto s = sim::load_scenario(o->base);
    sim::apply_overlay(s, o->vehicle);
    for (const auto& a : o->sets) sim::apply_override(s, a);
    const auto m = o->socs.empty() ? ridelog::margin(s) : ridelog::margin(s, o->socs);
    std::printf("%s", o->json ? (ridelog::margin_json(m) + "\n").c_str() : ridelog::margin_text(m).c_str());
  });
}

void add_twin(CLI::App* group) {
  struct Opts {
    std::string scenario = "ride/cruise_25kmh", controller = "lqg", out;
    std::vector<std::string> sets;
    bool no_pwm = false, no_phase = false;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = group->add_subcommand(
      "twin", "Write a ride log made by the twin: a run of a scenario as WheelLog's CSV, at 5 Hz with its\n"
              "rounding and sensor noise (docs/LOGS.md): parameters known exactly, for trying the fit.");
  cmd->add_option("--scenario", o->scenario, "A riding scenario")->capture_default_str();
  cmd->add_option("--controller", o->controller, controller_help())->capture_default_str();
  cmd->add_option("--set", o->sets, "Override a scenario key (repeatable)")->type_name("KEY=VALUE");
  cmd->add_option("--out", o->out, "The log to write")->type_name("FILE")->required();
  cmd->add_flag("--no-pwm", o->no_pwm, "Leave the pwm column empty");
  cmd->add_flag("--no-phase-current", o->no_phase, "Leave the phase_current column empty");
  cmd->callback([o] {
    auto s = sim::load_scenario(o->scenario);
    for (const auto& a : o->sets) sim::apply_override(s, a);
    const auto r = sim::run(s, sim::parse_controller(o->controller), true);
    ridelog::TwinLogOptions t;
    t.pwm = !o->no_pwm;
    t.phase_current = !o->no_phase;
    io::write_atomic(o->out, ridelog::twin_wheellog_csv(r, s.wip, t));
  });
}

} // namespace

void add_log_command(CLI::App& root) {
  auto* log = root.add_subcommand("log", "Ride logs of a real wheel: import, fit, margin (docs/LOGS.md)");
  log->require_subcommand(1);
  add_import(log);
  add_fit(log);
  add_margin(log);
  add_twin(log);
}

} // namespace amlfc::app
