// amlfc demo: the main job on built-in defaults. Until the paper comparison exists, it runs the
// five scenarios of SPEC section 7 with AMLFC and, for reference, with the fixed fuzzy controller.
#include <cstdio>

#include "commands.hpp"
#include "sim/runner.hpp"
#include "sim/scenario.hpp"

namespace amlfc::app {

void add_demo_command(CLI::App& root) {
  auto* cmd =
      root.add_subcommand("demo", "The main job on built-in defaults: the five paper scenarios, simulated\n"
                                  "with AMLFC and with the fixed fuzzy controller, one summary line each.");
  cmd->callback([] {
    std::printf("amlfc demo: the five scenarios of the paper (SPEC section 7), 20 s each, 100 kg rider.\n"
                "RMSE is eq. 23 over N = 4000 samples of the true angle error.\n\n");
    for (const auto& name : sim::list_scenarios()) {
      const auto scenario = sim::load_scenario(name);
      for (auto kind : {sim::ControllerKind::amlfc, sim::ControllerKind::fuzzy})
        std::printf("%s\n", sim::summary_line(sim::run(scenario, kind, false)).c_str());
    }
    std::printf("\nOne run in detail: amlfc run --scenario balance --out balance.csv --json\n");
  });
}

} // namespace amlfc::app
