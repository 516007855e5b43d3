// SPDX-License-Identifier: Apache-2.0
#include "tune/tune.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/runner.hpp"
#include "sim/scenario.hpp"
#include "sim/tuning.hpp"

namespace amlfc::tune {
namespace {

TEST(NelderMead, FindsTheMinimumOfAnOffsetQuadratic) {
  int calls = 0;
  const auto r = nelder_mead<3>(
      [&](const std::array<double, 3>& x) {
        ++calls;
        return (x[0] - 1) * (x[0] - 1) + 2 * (x[1] + 2) * (x[1] + 2) + 0.5 * (x[2] - 0.3) * (x[2] - 0.3) + 7;
      },
      {0, 0, 0}, {0.5, 0.5, 0.5}, 2000, 1e-14);
  EXPECT_NEAR(r.x[0], 1, 1e-4);
  EXPECT_NEAR(r.x[1], -2, 1e-4);
  EXPECT_NEAR(r.x[2], 0.3, 1e-4);
  EXPECT_NEAR(r.f, 7, 1e-8);
  EXPECT_EQ(r.evaluations, calls);
}

TEST(NelderMead, SolvesRosenbrockFromTheClassicStart) {
  const auto r = nelder_mead<2>(
      [](const std::array<double, 2>& x) {
        return 100 * (x[1] - x[0] * x[0]) * (x[1] - x[0] * x[0]) + (1 - x[0]) * (1 - x[0]);
      },
      {-1.2, 1}, {0.1, 0.1}, 5000, 1e-16);
  EXPECT_NEAR(r.x[0], 1, 1e-3);
  EXPECT_NEAR(r.x[1], 1, 2e-3);
}

TEST(PidTuning, TunedGainsBeatThePapersOnTheirScenarios) {
  const std::vector<std::string> scenarios = {"balance", "move_forward"};
  const auto t = tune_pid(scenarios, 60);
  double paper = 0;
  for (const auto& s : scenarios)
    paper += sim::run(sim::load_scenario(s), sim::ControllerKind::pid, false).metrics.rmse_deg / 2;
  EXPECT_LT(t.mean_rmse_deg, paper);
  EXPECT_GE(t.pid.kp, 0.0);
  EXPECT_GE(t.pid.ki, 0.0);
  EXPECT_GE(t.pid.kd, 0.0);
  const auto toml = pid_tuning_toml(t, scenarios, "amlfc tune pid");
  EXPECT_NE(toml.find("# Made by: amlfc tune pid"), std::string::npos);
  const auto back = sim::parse_scenario(toml, "tuned.toml").pid; // the overlay is a valid scenario file
  EXPECT_NEAR(back.kp, t.pid.kp, 1e-5 * t.pid.kp);
}

TEST(PidTuning, ARunCostsItsRmsePlusTheWeightedRippleAndHeatAboveTheirFreeLevels) {
  sim::Metrics m;
  m.rmse_deg = 0.1;
  m.current_ripple_a = 12.0;
  m.riding = true;
  m.ride.peak_motor_temp_c = 95.0;
  EXPECT_EQ(pid_run_cost(m, {}), 0.1); // no weights: the RMSE alone, as before
  const PidCost c{0.02, 5.0, 0.01, 80.0};
  EXPECT_NEAR(pid_run_cost(m, c), 0.1 + 0.02 * 7.0 + 0.01 * 15.0, 1e-15);
  m.current_ripple_a = 3.0; // below the free levels: nothing added
  m.ride.peak_motor_temp_c = 60.0;
  EXPECT_EQ(pid_run_cost(m, c), 0.1);
  m.fell = true;
  EXPECT_EQ(pid_run_cost(m, c), 100.0);
}

TEST(PidTuning, TheShippedTunedGainsAreBuiltInAndUsedByPidTuned) {
  const auto p = sim::tuned_pid_params();
  EXPECT_NE(p.kp, core::PidParams<double>{}.kp);
  const auto s = sim::load_scenario("balance");
  EXPECT_LT(sim::run(s, sim::ControllerKind::pid_tuned, false).metrics.rmse_deg,
            sim::run(s, sim::ControllerKind::pid, false).metrics.rmse_deg);
}

} // namespace
} // namespace amlfc::tune
