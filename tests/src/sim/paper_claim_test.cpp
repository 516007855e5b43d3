// The paper's claim (section IV.B, Table 2) on the digital twin, over several seeds: AMLFC's RMSE
// is below the fixed fuzzy controller's, the paper-gain PID's and AFSMC's in balance,
// nonzero_initial and move_forward. And the measurement behind AMLFC's defaults on the vehicle.
#include <gtest/gtest.h>

#include <cstdio>

#include "sim/runner.hpp"

namespace amlfc::sim {
namespace {

/// Mean of a metric over seeds 1..n.
template <typename F> double mean_over_seeds(const Scenario& base, int n, F&& metric) {
  double sum = 0;
  for (int seed = 1; seed <= n; ++seed) {
    Scenario s = base;
    s.seed = static_cast<std::uint64_t>(seed);
    sum += metric(s);
  }
  return sum / n;
}

TEST(PaperClaim, AmlfcHasTheLowestRmseOfThePapersFourControllersInItsThreeCases) {
  constexpr int kSeeds = 4;
  for (const char* name : {"balance", "nonzero_initial", "move_forward"}) {
    const Scenario base = load_scenario(name);
    auto rmse = [&](ControllerKind k) {
      return mean_over_seeds(base, kSeeds, [&](const Scenario& s) {
        const auto m = run(s, k, false).metrics;
        EXPECT_FALSE(m.fell) << name << " " << to_string(k) << " seed " << s.seed;
        return m.rmse_deg;
      });
    };
    const double amlfc = rmse(ControllerKind::amlfc);
    for (ControllerKind k : {ControllerKind::fuzzy, ControllerKind::pid, ControllerKind::afsmc})
      EXPECT_LT(amlfc, rmse(k)) << name << ": amlfc " << amlfc << " deg against " << to_string(k);
  }
}

/// The measurement behind AMLFC's defaults on the vehicle (docs/CONTROLLER.md). Not run by ctest
/// (about a minute); run it with
///   build/tests/src_sim_paper_claim_test --gtest_also_run_disabled_tests --gtest_filter='*Sweep*'
TEST(PaperClaim, DISABLED_SweepAmlfcParametersOnTheVehicle) {
  constexpr int kSeeds = 8;
  const char* names[] = {"balance", "nonzero_initial", "move_forward"};
  std::printf("mean over seeds 1..%d: RMSE [deg] (RMS duty, saturated [s]); F: a fall\n", kSeeds);
  std::printf("tau_p [s] beta_max E floor [deg] DE floor [deg/s] | balance | nonzero_initial | "
              "move_forward\n");
  for (double tau : {0.05, 0.1, 0.2, 0.5})
    for (double beta_max : {0.05, 0.2, 0.5})
      for (double e_floor : {0.25, 1.5})
        for (double de_floor : {1.0, 6.0}) {
          std::printf("%9.2f %8.2f %14.2f %16.1f |", tau, beta_max, e_floor, de_floor);
          for (const char* name : names) {
            Scenario base = load_scenario(name);
            base.amlfc.tau_p_s = tau;
            base.amlfc.beta_max = beta_max;
            base.amlfc.e_bounds.width_min = e_floor;
            base.amlfc.de_bounds.width_min = de_floor;
            int falls = 0;
            double duty = 0, sat = 0;
            const double r = mean_over_seeds(base, kSeeds, [&](const Scenario& s) {
              const auto m = run(s, ControllerKind::amlfc, false).metrics;
              falls += m.fell;
              duty += m.rms_duty / kSeeds;
              sat += m.saturated_s / kSeeds;
              return m.rmse_deg;
            });
            std::printf(" %.3f (%.2f, %4.1f)%s", r, duty, sat, falls ? " F" : "");
          }
          std::printf("\n");
        }
}

} // namespace
} // namespace amlfc::sim
