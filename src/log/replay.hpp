// SPDX-License-Identifier: Apache-2.0
#pragma once
/// The fit's worth on data it has not seen (docs/LOGS.md, "Validation"): the held-out part of the
/// log replayed through the twin (the log's speed as the rider's speed profile, on a level road)
/// and its battery current, voltage and duty against the log's, beside a naive predictor.

#include <string>
#include <vector>

#include "log/fit.hpp"
#include "sim/controllers.hpp"

namespace amlfc::ridelog {

/// The errors of one channel over the held-out rows.
struct ChannelError {
  std::string channel; // current_a, voltage_v, pwm_pct
  std::size_t rows = 0;
  double rms = 0, max = 0;             // the twin's
  double naive_rms = 0, naive_max = 0; // the fit part's mean, held
};

struct Validation {
  double from_s = 0, to_s = 0;
  double soc = 0;    // the state of charge the replay starts from (the first held-out row's voltage)
  bool fell = false; // the twin fell during the replay (the errors are then up to the fall)
  std::vector<ChannelError> errors;
  // The held-out rows' times and the twin's predictions there, for the report and Python.
  std::vector<double> t_s, current_a, voltage_v, pwm_pct;
};

/// Replays the held-out part of `log` through `vehicle` (a scenario with the fit's overlay applied),
/// from the state of charge the first held-out row's voltage gives.
Validation validate_fit(const RideLog& log, const LogSummary& summary, const FitResult& fit,
                        const sim::Scenario& vehicle, const sim::ControllerChoice& controller);

std::string validation_text(const Validation& v);
/// The fit and its validation as one JSON object, as `amlfc log fit --json` prints under "fit" and
/// amlfc.log_fit returns (non-finite numbers as null).
std::string fit_json(const FitResult& f, const Validation& v);

} // namespace amlfc::ridelog
