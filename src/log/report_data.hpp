// SPDX-License-Identifier: Apache-2.0
#pragma once
/// What `amlfc report --log` shows of a ride log (docs/REPORT.md, "Ride log"), as one JSON object
/// the report draws: the numbers are those `amlfc log fit --json` and `amlfc log margin --json`
/// print, computed by the same functions, with the series the charts need.

#include <string>

#include "log/fit.hpp"
#include "log/replay.hpp"
#include "sim/scenario.hpp"

namespace amlfc::ridelog {

/// {"file", "vehicle", "summary" (log import's), "fit" (log fit's "fit"), "margin" (log margin
/// VEHICLE's), "margin_at_log" (log margin VEHICLE --soc SOC's, SOC the replay's start),
/// "replay": {"t_s", "measured": {current_a, voltage_v, power_w}, "predicted": {...}},
/// "duty": {"soc", "speed_kmh", one curve per margin ride}}. `margin_vehicle` is the fit's
/// vehicle or the overlay given (named by `vehicle`). Non-finite numbers as null.
std::string report_json(const RideLog& log, const LogSummary& summary, const FitResult& fit,
                        const Validation& validation, const sim::Scenario& margin_vehicle,
                        const std::string& vehicle);

} // namespace amlfc::ridelog
