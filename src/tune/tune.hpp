// SPDX-License-Identifier: Apache-2.0
#pragma once
/// Tuning the baselines fairly: Nelder-Mead over the PID gains for the lowest mean RMSE over a set
/// of scenarios, so that AMLFC is compared against a good PID, not only the paper's.

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "amlfc/core/pid.hpp"
#include "sim/run_metrics.hpp"

namespace amlfc::tune {

/// Minimises f over R^N with Nelder-Mead (reflection 1, expansion 2, contraction 1/2, shrink 1/2)
/// from x0 with initial steps; stops after max_evals evaluations or when the simplex's values
/// spread less than f_tol. Returns the best point and its value.
template <std::size_t N> struct NelderMeadResult {
  std::array<double, N> x;
  double f;
  int evaluations;
};
template <std::size_t N>
NelderMeadResult<N> nelder_mead(const std::function<double(const std::array<double, N>&)>& f,
                                std::array<double, N> x0, std::array<double, N> step, int max_evals,
                                double f_tol);

/// What a run costs beyond its RMSE, so that a PID tuned on long rides does not buy a lower RMSE
/// with a limit cycle: each weight is off at 0 (the cost is then the RMSE alone).
struct PidCost {
  double ripple_weight_deg_per_a = 0; // [deg/A] per A of current ripple above ripple_free_a, [0, 10]
  double ripple_free_a = 0;           // [A] ripple that costs nothing (the ride's own), [0, 100]
  double heat_weight_deg_per_c = 0;   // [deg/degC] per degC of peak winding above heat_free_c, [0, 10]
  double heat_free_c = 0;             // [degC] winding temperature that costs nothing, [0, 200]
};

/// One run's cost [deg]: RMSE + the weights' terms; a fall costs 100 deg.
double pid_run_cost(const sim::Metrics& m, const PidCost& c);

struct PidTuning {
  core::PidParams<double> pid;
  double mean_rmse_deg; // the mean cost, the RMSE where the cost's weights are 0
  int evaluations;
};

/// Gains (kp, ki, kd >= 0) minimising the mean cost over `scenarios` (names or scenario files),
/// Nelder-Mead from `start` (the paper's gains by default).
PidTuning tune_pid(const std::vector<std::string>& scenarios, int max_evals, const PidCost& cost = {},
                   const core::PidParams<double>& start = {});

/// The TOML overlay for tuning/pid_tuned.toml, with the command that made it.
std::string pid_tuning_toml(const PidTuning& t, const std::vector<std::string>& scenarios,
                            const std::string& command);

} // namespace amlfc::tune
