// SPDX-License-Identifier: Apache-2.0
// The twin's logs against what riders' logs show (docs/LOGS.md, "The rider"): written as WheelLog's
// CSV and read back, a twin ride is measured as the public logs were: its launch from 2 to 10 km/h
// and how closely it follows speed swings of +-3 km/h every 7 s.

#include "log/twin_log.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "log/ride_log.hpp"
#include "sim/overlay.hpp"

namespace amlfc::ridelog {
namespace {

// The public logs' launches, 2 to 10 km/h on the speed averaged over 1 s: 0.77 and 0.79 m/s^2.
constexpr double kLogLaunchMps2 = 0.78;

RideLog twin_log(const std::vector<std::string>& sets) {
  sim::Scenario s = sim::load_scenario("ride/cruise_25kmh");
  for (const auto& a : sets) sim::apply_override(s, a);
  const sim::RunResult r = sim::run(s, sim::parse_controller("lqg"), true);
  EXPECT_FALSE(r.metrics.fell);
  return parse_log(twin_wheellog_csv(r, s.wip), "twin.csv");
}

/// The log's speed averaged over 1 s about each row, km/h (as the fit's replay takes it).
std::vector<double> averaged_kmh(const RideLog& log) {
  const auto& v = log.at("speed_kmh");
  std::vector<double> out;
  for (std::size_t k = 0; k < log.size(); ++k) {
    double sum = 0;
    int n = 0;
    for (std::size_t j = 0; j < log.size(); ++j)
      if (std::abs(log.t_s[j] - log.t_s[k]) < 0.5) sum += v[j], ++n;
    out.push_back(sum / n);
  }
  return out;
}

/// The time at which the averaged speed first reaches `kmh`, interpolated between rows.
double first_reaching(const RideLog& log, const std::vector<double>& v, double kmh) {
  for (std::size_t k = 1; k < v.size(); ++k)
    if (v[k] >= kmh && v[k - 1] < kmh)
      return log.t_s[k - 1] + (kmh - v[k - 1]) / (v[k] - v[k - 1]) * (log.t_s[k] - log.t_s[k - 1]);
  return std::nan("");
}

double launch_mps2(const RideLog& log) {
  const auto v = averaged_kmh(log);
  return (10 - 2) / 3.6 / (first_reaching(log, v, 10) - first_reaching(log, v, 2));
}

TEST(TwinLog, TheTwinLaunchesFromStandstillAsTheRidersLogsDo) {
  // The cruise asks 0 to 25 km/h in 6 s (1.16 m/s^2), a step asks at once: the rider's own launch
  // sets the pace of both.
  const double cruise = launch_mps2(twin_log({"scenario.duration_s=12"}));
  const double step =
      launch_mps2(twin_log({"scenario.duration_s=12", "rider.speed_profile=[[0,0],[1,0],[1.1,25],[12,25]]"}));
  EXPECT_NEAR(cruise, kLogLaunchMps2, 0.08);
  EXPECT_NEAR(step, kLogLaunchMps2, 0.08);
}

TEST(TwinLog, TheTwinFollowsSpeedSwingsWithoutLag) {
  // 20 +- 3 km/h every 7 s: the first harmonic of the logged speed over 15-60 s, by least squares
  // at the swing's frequency, gives its amplitude and its lag behind the profile.
  const double period_s = 7, w = 2 * std::numbers::pi / period_s;
  std::string profile = "rider.speed_profile=[[0,20]";
  for (int k = 1; k <= 240; ++k) {
    const double t = 0.25 * k;
    profile += ",[" + std::to_string(t) + "," + std::to_string(20 + 3 * std::sin(w * t)) + "]";
  }
  profile += "]";
  const RideLog log = twin_log({"scenario.duration_s=60", profile, "initial.v_mps=5.5556"});
  const auto& v = log.at("speed_kmh");
  // Normal equations of v = a sin(w t) + b cos(w t) + c.
  double m[3][3] = {}, r[3] = {};
  for (std::size_t k = 0; k < log.size(); ++k) {
    if (log.t_s[k] < 15) continue;
    const double x[3] = {std::sin(w * log.t_s[k]), std::cos(w * log.t_s[k]), 1};
    for (int i = 0; i < 3; ++i) {
      r[i] += x[i] * v[k];
      for (int j = 0; j < 3; ++j) m[i][j] += x[i] * x[j];
    }
  }
  for (int i = 0; i < 3; ++i) // Gauss-Jordan: the matrix is well conditioned over 6 periods
    for (int j = 0; j < 3; ++j) {
      if (i == j) continue;
      const double f = m[j][i] / m[i][i];
      for (int k = 0; k < 3; ++k) m[j][k] -= f * m[i][k];
      r[j] -= f * r[i];
    }
  const double a = r[0] / m[0][0], b = r[1] / m[1][1], c = r[2] / m[2][2];
  const double amplitude_kmh = std::hypot(a, b), lag_s = std::atan2(-b, a) / w;
  EXPECT_NEAR(c, 20, 0.5);
  EXPECT_NEAR(amplitude_kmh, 3, 0.3);
  EXPECT_NEAR(lag_s, 0, 0.3) << "the rider follows a 7 s swing late (it was 1.2 s before the preview)";
}

} // namespace
} // namespace amlfc::ridelog
