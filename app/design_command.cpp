// amlfc design lqr: the LQR baseline's design on the nominal vehicle.
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "design/lqr_design.hpp"
#include "sim/plant.hpp"

namespace amlfc::app {

void add_design_command(CLI::App& root) {
  auto* design = root.add_subcommand("design", "Design a model-based baseline on the nominal vehicle.");
  design->require_subcommand(1);
  struct Opts {
    double ts_s = 0.005;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  auto* lqr = design->add_subcommand(
      "lqr",
      "Discrete LQR on the vehicle linearised at upright (state theta [rad], omega [rad/s], y [m],\n"
      "v [m/s]; input duty): prints the zero-order-hold A and B at the control period, Q, R (Bryson's\n"
      "rule), the gain K (duty = -K x) and the closed-loop poles.");
  lqr->add_option("--ts", o->ts_s, "Control period [s]")->check(CLI::Range(1e-4, 0.1))->capture_default_str();
  lqr->add_flag("--json", o->json, "Print the design as one JSON object");
  lqr->callback([o] {
    const auto d = design::design_lqr(sim::WipParams{}, o->ts_s);
    std::printf("%s\n", o->json ? design::lqr_design_json(d).c_str() : design::lqr_design_text(d).c_str());
  });
}

} // namespace amlfc::app
