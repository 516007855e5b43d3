// amlfc demo: the main job on built-in defaults. Until the simulator exists, it evaluates the
// default controller, written to .fis text and read back as `amlfc fis eval` does, over a grid.
#include <cmath>
#include <cstdio>

#include "amlfc/core/fuzzy_system.hpp"
#include "commands.hpp"
#include "fis/fis.hpp"

namespace amlfc::app {

void add_demo_command(CLI::App& root) {
  auto* cmd =
      root.add_subcommand("demo", "The main job on built-in defaults: for now, the default controller's U\n"
                                  "over a grid of e [deg] x de [deg/s], through its exported .fis file.");
  cmd->callback([] {
    const auto model =
        fis::parse_fis(fis::write_fis(fis::to_model(core::default_system<double>(), "amlfc_default")),
                       "<built-in default .fis>");
    const fis::Evaluator eval(model);
    const double e_deg[] = {-6, -5, -2.5, -1, 0, 1, 2.5, 5, 6};
    const double de_dps[] = {-20, -10, -5, 0, 5, 10, 20};
    std::printf("Default AMLFC fuzzy system (SPEC section 3, Table 1), full grid, U normalised "
                "(duty = -k_out * U)\n\n");
    std::printf("%10s |", "e [deg]");
    for (double de : de_dps) std::printf(" %8.1f", de);
    std::printf("   <- de [deg/s]\n-----------+");
    for (std::size_t j = 0; j < sizeof de_dps / sizeof de_dps[0]; ++j) std::printf("---------");
    std::printf("\n");
    for (double e : e_deg) {
      std::printf("%10.2f |", e);
      for (double de : de_dps) {
        const auto r = eval(e, de);
        std::printf(" %8.4f", std::abs(r.u) < 5e-5 ? 0.0 : r.u); // no "-0.0000" for a -1e-17
      }
      std::printf("\n");
    }
    std::printf("\nInputs beyond the outer means (+-5 deg, +-20 deg/s) are clamped (Algorithm 3, step 1).\n"
                "Same table from a file: amlfc fis export --out default.fis && "
                "amlfc fis eval default.fis --e 1 --de 5\n");
  });
}

} // namespace amlfc::app
