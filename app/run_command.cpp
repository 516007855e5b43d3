// amlfc run: one closed-loop run of a scenario; CSV of every control sample, a summary or JSON.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "io/io.hpp"
#include "sim/runner.hpp"
#include "sim/scenario.hpp"

namespace amlfc::app {

void add_run_command(CLI::App& root) {
  struct Opts {
    std::string scenario = "balance", controller = "amlfc", out;
    std::vector<std::string> sets;
    bool json = false, list = false;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = root.add_subcommand(
      "run", "Run one closed loop of a scenario: plant (RK4, 1 ms), rider, sensors (12-bit ADC), outer\n"
             "position loop, controller (200 Hz), drive. Prints a summary: RMSE [deg] (eq. 23), fell,\n"
             "settling [s], peak angle [deg], final position error [m], RMS duty, saturated time [s].");
  cmd->add_option("--scenario", o->scenario, "A built-in scenario name or a .toml file (see --list)")
      ->type_name("NAME|FILE")
      ->capture_default_str();
  cmd->add_option("--controller", o->controller,
                  controller_help() + " Or " + kFisHelp)
      ->type_name("NAME")
      ->capture_default_str();
  cmd->add_option("--set", o->sets,
                  "Override a scenario key, e.g. --set vehicle.rider_mass_kg=80 (repeatable)")
      ->type_name("KEY=VALUE");
  cmd->add_option("--out", o->out, "Write the run's CSV (one row per control sample; names carry units)")
      ->type_name("FILE");
  cmd->add_flag("--json", o->json, "Print the metrics as one JSON object instead of the summary");
  cmd->add_flag("--list", o->list, "List the built-in scenarios and exit");
  cmd->callback([o] {
    if (o->list) {
      for (const auto& n : sim::list_scenarios()) std::printf("%s\n", n.c_str());
      return;
    }
    const auto kind = sim::parse_controller(o->controller);
    auto scenario = sim::load_scenario(o->scenario);
    for (const auto& s : o->sets) sim::apply_override(scenario, s);
    const auto result = sim::run(scenario, kind, !o->out.empty());
    if (!o->out.empty()) io::write_atomic(o->out, sim::to_csv(result));
    std::printf("%s\n", o->json ? sim::to_json(result).c_str() : sim::summary_line(result).c_str());
  });
}

} // namespace amlfc::app
