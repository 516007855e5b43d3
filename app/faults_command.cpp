// amlfc faults: the fault-injection table behind the safety supervisor (SPEC section 8).
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "sim/faults.hpp"

namespace amlfc::app {

void add_faults_command(CLI::App& root) {
  struct Opts {
    std::string controller = "amlfc";
    std::vector<std::string> files;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = root.add_subcommand(
      "faults",
      "Run the fault-injection scenarios (scenarios/faults/, built in; or the files given) behind the\n"
      "safety supervisor and print one row per fault: detected (and the reason), time from the\n"
      "injection to the detection [ms], time until the motor was zeroed [ms], and the outcome\n"
      "(recovered / safe_stop / fell) beside the one the file expects.\n"
      "Exit codes: 0 every outcome as expected, 1 some not, 2 bad input.");
  cmd->add_option("scenarios", o->files,
                  "Scenario files with an [expect] section (default: the built-in faults)")
      ->type_name("FILE...");
  cmd->add_option("--controller", o->controller, "amlfc, fuzzy, pid, afsmc, lqr or pid-tuned")
      ->capture_default_str();
  cmd->add_flag("--json", o->json,
                "Print {\"controller\": ..., \"faults\": [{...}, ...]} instead of the table");
  cmd->callback([o] {
    const auto kind = sim::parse_controller(o->controller);
    const auto rows = sim::run_faults(o->files.empty() ? sim::list_faults() : o->files, kind);
    std::printf("%s", o->json ? (sim::faults_json(rows, kind) + "\n").c_str()
                              : sim::faults_text(rows, kind).c_str());
    for (const auto& r : rows)
      if (!r.as_expected) {
        std::fflush(stdout);
        std::exit(1);
      }
  });
}

} // namespace amlfc::app
