// The controllers closed around the small linearised pendulum of linear_pendulum.hpp.
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "amlfc/core/amlfc.hpp"
#include "core/linear_pendulum.hpp"

namespace amlfc::core {
namespace {

using test::run_pendulum;

/// One seeded run of any controller with the common step(params, state, e, de) interface.
template <typename T, typename Params, typename State>
test::PendulumRun run_controller(const Params& p, State& st, double theta0, std::uint64_t seed) {
  return run_pendulum<T>(
      [&](T e, T de, bool& valid) {
        const auto o = step(p, st, e, de);
        valid = o.valid();
        return o.u;
      },
      theta0, seed);
}

test::PendulumRun run_fixed(double theta0, std::uint64_t seed) {
  FuzzyState st;
  return run_controller<double>(default_fuzzy_params<double>(), st, theta0, seed);
}

template <typename T> test::PendulumRun run_amlfc(double theta0, std::uint64_t seed) {
  const auto p = default_amlfc_params<T>();
  auto st = initial_state(p);
  return run_controller<T>(p, st, theta0, seed);
}

TEST(ClosedLoop, AmlfcHasLowerRmseThanTheFixedControllerOnTheSameSeededRuns) {
  for (double theta0 : {0.0, 5.0}) {
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      const auto fixed = run_fixed(theta0, seed);
      const auto adaptive = run_amlfc<double>(theta0, seed);
      ASSERT_FALSE(fixed.fell);
      ASSERT_FALSE(adaptive.fell);
      EXPECT_EQ(adaptive.invalid, 0);
      EXPECT_LT(adaptive.rmse_deg, fixed.rmse_deg) << "theta0 " << theta0 << " seed " << seed;
    }
  }
}

TEST(ClosedLoop, SameSeedGivesTheSameRun) {
  const auto a = run_amlfc<double>(5.0, 3), b = run_amlfc<double>(5.0, 3);
  EXPECT_EQ(a.rmse_deg, b.rmse_deg);
  EXPECT_EQ(a.peak_deg, b.peak_deg);
  EXPECT_NE(run_amlfc<double>(5.0, 4).rmse_deg, a.rmse_deg);
}

TEST(ClosedLoop, FloatAndDoubleAgreeOnTheSameInputSequence) {
  // Bound: |U_float - U_double| <= 2e-4 at every step of a replayed closed-loop input sequence,
  // and the two closed loops' RMSE within 1e-5 deg. (Measured: <= 4.2e-5 and <= 3.4e-7 on these
  // seeds. With larger beta_max the adaptation amplifies rounding and the two diverge; see
  // docs/CONTROLLER.md.)
  for (double theta0 : {0.0, 5.0}) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      const auto pd = default_amlfc_params<double>();
      auto sd = initial_state(pd);
      std::vector<std::pair<float, float>> inputs;
      run_pendulum<double>(
          [&](double e, double de, bool& valid) {
            inputs.emplace_back(static_cast<float>(e), static_cast<float>(de));
            const auto o = step(pd, sd, static_cast<double>(inputs.back().first),
                                static_cast<double>(inputs.back().second));
            valid = o.valid();
            return o.u;
          },
          theta0, seed);
      sd = initial_state(pd);
      const auto pf = default_amlfc_params<float>();
      auto sf = initial_state(pf);
      double worst = 0;
      for (const auto& [e, de] : inputs) {
        const double ud = step(pd, sd, static_cast<double>(e), static_cast<double>(de)).u;
        const float uf = step(pf, sf, e, de).u;
        worst = std::max(worst, std::abs(ud - static_cast<double>(uf)));
      }
      EXPECT_LE(worst, 2e-4) << "theta0 " << theta0 << " seed " << seed;
      EXPECT_NEAR(run_amlfc<float>(theta0, seed).rmse_deg, run_amlfc<double>(theta0, seed).rmse_deg, 1e-5);
    }
  }
}

} // namespace
} // namespace amlfc::core

namespace amlfc::core {
namespace {

/// The measurement behind the defaults tau_p = 0.5 s and beta_max = 0.05 (docs/CONTROLLER.md).
/// Not run by ctest (it takes ~20 s); run it with
///   build/tests/core_closed_loop_test --gtest_also_run_disabled_tests --gtest_filter='*Sweep*'
TEST(ClosedLoop, DISABLED_SweepTauPAndBetaMax) {
  constexpr int kSeeds = 40;
  for (double theta0 : {0.0, 5.0}) {
    double fixed = 0;
    for (int s = 0; s < kSeeds; ++s) fixed += run_fixed(theta0, 100 + s).rmse_deg / kSeeds;
    std::printf("theta0 %.0f deg: fixed fuzzy RMSE %.4f deg\n", theta0, fixed);
    std::printf("  tau_p [s]  beta_max  RMSE [deg]  falls  mean |dU| per step\n");
    for (double tau : {0.05, 0.1, 0.3, 0.5, 1.0})
      for (double beta_max : {0.02, 0.05, 0.2, 5.0}) {
        double rmse = 0, du = 0;
        int falls = 0;
        for (int s = 0; s < kSeeds; ++s) {
          auto p = default_amlfc_params<double>();
          p.tau_p_s = tau;
          p.beta_max = beta_max;
          auto st = initial_state(p);
          double prev = 0, sum_du = 0;
          int n = 0;
          const auto r = run_pendulum<double>(
              [&](double e, double de, bool& valid) {
                const auto o = step(p, st, e, de);
                valid = o.valid();
                sum_du += std::abs(o.u - prev);
                prev = o.u;
                ++n;
                return o.u;
              },
              theta0, 100 + s);
          rmse += r.rmse_deg / kSeeds;
          du += sum_du / n / kSeeds;
          falls += r.fell;
        }
        std::printf("  %9.2f  %8.2f  %10.4f  %5d  %.4f\n", tau, beta_max, rmse, falls, du);
        if (tau == 0.5 && beta_max == 0.05) {
          EXPECT_EQ(falls, 0);
          EXPECT_LT(rmse, fixed);
        }
      }
  }
}

} // namespace
} // namespace amlfc::core
