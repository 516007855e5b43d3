// SPDX-License-Identifier: Apache-2.0
// amlfc tune pid: PID gains for the lowest RMSE, so that AMLFC meets a good PID, not only the paper's.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "io/io.hpp"
#include "tune/tune.hpp"

namespace amlfc::app {
namespace {

/// The cost's options as the command line gave them, for the overlay's "Made by" line.
std::string cost_args(const tune::PidCost& c) {
  if (c.ripple_weight_deg_per_a == 0 && c.heat_weight_deg_per_c == 0) return "";
  return " --ripple-weight " + io::short_number(c.ripple_weight_deg_per_a) + " --ripple-free " +
         io::short_number(c.ripple_free_a) + " --heat-weight " + io::short_number(c.heat_weight_deg_per_c) +
         " --heat-free " + io::short_number(c.heat_free_c);
}

std::string start_args(const std::vector<double>& g) {
  if (g.size() != 3) return "";
  return " --start " + io::short_number(g[0]) + "," + io::short_number(g[1]) + "," + io::short_number(g[2]);
}

} // namespace

void add_tune_command(CLI::App& root) {
  auto* tune = root.add_subcommand("tune", "Tune a baseline's gains in simulation.");
  tune->require_subcommand(1);
  struct Opts {
    std::vector<std::string> scenarios{"balance", "move_forward"};
    int evals = 300;
    tune::PidCost cost;
    std::vector<double> start; // kp, ki, kd; empty: the paper's
    std::string out;
  };
  auto o = std::make_shared<Opts>();
  auto* pid = tune->add_subcommand(
      "pid", "Nelder-Mead over kp [1/deg], ki [1/(deg s)], kd [1/(deg/s)] from the paper's\n"
             "gains, for the lowest mean RMSE [deg] (eq. 23); a fall costs 100 deg.");
  pid->add_option("--scenarios", o->scenarios, "Scenarios to average over")
      ->delimiter(',')
      ->capture_default_str();
  pid->add_option("--evals", o->evals, "Most objective evaluations (each runs every scenario)")
      ->check(CLI::Range(10, 100000))
      ->capture_default_str();
  pid->add_option("--ripple-weight", o->cost.ripple_weight_deg_per_a,
                  "Cost [deg/A] per A of current ripple above --ripple-free (0: RMSE only)")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  pid->add_option("--ripple-free", o->cost.ripple_free_a, "Current ripple [A] that costs nothing")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  pid->add_option("--heat-weight", o->cost.heat_weight_deg_per_c,
                  "Cost [deg/degC] per degC of peak winding temperature above --heat-free (0: off)")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  pid->add_option("--heat-free", o->cost.heat_free_c, "Winding temperature [degC] that costs nothing")
      ->check(CLI::Range(0.0, 200.0))
      ->capture_default_str();
  pid->add_option("--start", o->start, "Start the search at KP,KI,KD (default: the paper's gains)")
      ->delimiter(',')
      ->expected(3)
      ->check(CLI::Range(0.0, 100.0));
  pid->add_option("--out", o->out, "Write the gains as a TOML overlay (tuning/pid_tuned.toml is pid-tuned's)")
      ->type_name("FILE");
  pid->callback([o] {
    core::PidParams<double> start;
    if (o->start.size() == 3) {
      start.kp = o->start[0];
      start.ki = o->start[1];
      start.kd = o->start[2];
    }
    const auto t = tune::tune_pid(o->scenarios, o->evals, o->cost, start);
    std::string scen;
    for (const auto& s : o->scenarios) scen += (scen.empty() ? "" : ",") + s;
    const std::string command = "amlfc tune pid --scenarios " + scen + " --evals " +
                                std::to_string(o->evals) + cost_args(o->cost) + start_args(o->start) +
                                (o->out.empty() ? "" : " --out " + o->out);
    const std::string toml = tune::pid_tuning_toml(t, o->scenarios, command);
    if (!o->out.empty()) io::write_atomic(o->out, toml);
    std::printf("%s", toml.c_str());
  });
}

} // namespace amlfc::app
