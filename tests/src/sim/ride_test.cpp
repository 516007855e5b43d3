// SPDX-License-Identifier: Apache-2.0
// Riding at speed through the closed loop (docs/RIDING.md): the ride scenarios, their metrics
// against what the samples and the model say independently, and the riding terms of the runner.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "sim/runner.hpp"

namespace amlfc::sim {
namespace {

RunResult ride(const std::string& name, ControllerKind k, bool record = false) {
  return run(load_scenario(name), k, record);
}

TEST(Ride, AmlfcCruisesAt25KmhWithinTheDutyAndPitchTargets) {
  const auto r = ride("ride/cruise_25kmh", ControllerKind::amlfc);
  ASSERT_TRUE(r.metrics.riding);
  EXPECT_FALSE(r.metrics.fell);
  EXPECT_GE(r.metrics.ride.max_speed_kmh, 24.0);
  EXPECT_LE(r.metrics.ride.peak_duty, 0.85);
  EXPECT_LE(r.metrics.ride.pitch_rmse_deg, 1.0);
  EXPECT_EQ(r.metrics.ride.fall_cause, FallCause::none);
}

TEST(Ride, AmlfcAndTheLqgRideEveryRideAnObeyingRiderCanRide) {
  for (const char* name :
       {"ride/cruise_25kmh", "ride/hill_10pct", "ride/headwind", "ride/bump_at_speed", "ride/low_battery"})
    for (auto k : {ControllerKind::amlfc, ControllerKind::lqg}) {
      const auto r = ride(name, k);
      EXPECT_FALSE(r.metrics.fell) << name << " " << to_string(k) << ": "
                                   << to_string(r.metrics.ride.fall_cause);
      EXPECT_GT(r.metrics.ride.distance_m, 50) << name << " " << to_string(k);
    }
}

TEST(Ride, ARiderWhoIgnoresThePushbackAt55KmhNosedivesAtTheDutyLimit) {
  for (auto k : {ControllerKind::amlfc, ControllerKind::lqg}) {
    const auto r = ride("ride/overspeed_ignoring_pushback", k);
    EXPECT_TRUE(r.metrics.fell) << to_string(k);
    EXPECT_EQ(r.metrics.ride.fall_cause, FallCause::duty_limit) << to_string(k);
    EXPECT_GT(r.metrics.ride.pushback_s, 0) << "the nose lifted before the fall";
    // Past the 0.8 pushback duty (about 42 km/h on the full pack) and short of the no-load 55.
    EXPECT_GT(r.metrics.ride.max_speed_kmh, 40) << to_string(k);
    EXPECT_LT(r.metrics.ride.max_speed_kmh, 52) << to_string(k);
  }
}

TEST(Ride, AnObeyingRiderWithTheSameProfileRidesOnBelowThePushbackSpeed) {
  auto s = load_scenario("ride/overspeed_ignoring_pushback");
  s.lean.obeys_pushback = true;
  const auto r = run(s, ControllerKind::amlfc, false);
  EXPECT_FALSE(r.metrics.fell) << to_string(r.metrics.ride.fall_cause);
  EXPECT_GT(r.metrics.ride.pushback_s, 0);
  EXPECT_LT(r.metrics.ride.max_speed_kmh, 46);
}

TEST(Ride, TheSamplesAgreeWithTheMetricsAndTheLeanGeometry) {
  const auto r = ride("ride/cruise_25kmh", ControllerKind::amlfc, true);
  ASSERT_FALSE(r.samples.empty());
  double max_kmh = 0, sum_e2 = 0;
  for (const Sample& x : r.samples) {
    // psi = theta + phi: the COM angle is the platform pitch plus the rider's lean.
    EXPECT_NEAR(x.com_deg, x.theta_deg + x.lean_deg, 1e-9);
    EXPECT_NEAR(x.speed_kmh, 3.6 * x.v_mps, 1e-9);
    max_kmh = std::max(max_kmh, x.speed_kmh);
    sum_e2 += (x.ref_deg - x.theta_deg) * (x.ref_deg - x.theta_deg);
    EXPECT_GT(x.battery_v, 70); // a full 20S pack sags from 84 V, never near empty here
    EXPECT_LE(x.battery_v, 84.0 + 1e-9 + 0.15 * 40 /* regeneration at most 40 A */);
  }
  // The control samples see the speed every 5 ms; the metric every 1 ms plant step.
  EXPECT_NEAR(r.metrics.ride.max_speed_kmh, max_kmh, 0.05);
  EXPECT_NEAR(r.metrics.ride.pitch_rmse_deg, std::sqrt(sum_e2 / static_cast<double>(r.samples.size())), 1e-9);
  // Distance: |v| integrated. The ride goes forward but for the rocking at the start and the stop,
  // so it is the position reached and a little more.
  EXPECT_GE(r.metrics.ride.distance_m, r.samples.back().y_m);
  EXPECT_NEAR(r.metrics.ride.distance_m, r.samples.back().y_m, 0.005 * r.samples.back().y_m);
  EXPECT_NEAR(r.metrics.ride.mean_speed_kmh, r.metrics.ride.distance_m / r.metrics.simulated_s * 3.6, 1e-9);
  EXPECT_NEAR(r.metrics.ride.wh_per_km, r.metrics.ride.energy_wh / (r.metrics.ride.distance_m / 1000), 1e-9);
  EXPECT_NEAR(r.metrics.ride.duty_margin, 0.95 - r.metrics.ride.peak_duty, 1e-12);
}

TEST(Ride, TheBatteryGivesWhatTheStateOfChargeLost) {
  const auto s = load_scenario("ride/hill_10pct");
  const auto r = run(s, ControllerKind::amlfc, false);
  ASSERT_FALSE(r.metrics.fell);
  // Energy from the cells over the open-circuit voltage: between the lost charge times the lowest
  // and the highest pack OCV the run saw (both within one state of charge of the start).
  const double ah = s.battery.capacity_wh / (s.battery.cells * kCellNominalV);
  const double lost_ah = (s.battery.soc_initial - r.metrics.ride.soc_end) * ah;
  EXPECT_GT(lost_ah, 0);
  const double v_lo = s.battery.cells * cell_ocv_v(r.metrics.ride.soc_end);
  const double v_hi = s.battery.cells * cell_ocv_v(s.battery.soc_initial);
  EXPECT_GE(r.metrics.ride.energy_wh, lost_ah * v_lo * (1 - 1e-9));
  EXPECT_LE(r.metrics.ride.energy_wh, lost_ah * v_hi * (1 + 1e-9));
}

TEST(Ride, TheClimbCostsWhatLiftingTheVehicleCosts) {
  // 200 m up 10 %: m g h with h = 200 sin(atan 0.1) = 19.9 m; the descent gives part of it back, so
  // the hill ride costs more than the flat one, but less than the whole climb (regeneration).
  auto flat = load_scenario("ride/hill_10pct");
  flat.road.grade_profile.clear();
  const auto s = load_scenario("ride/hill_10pct");
  const auto hill = run(s, ControllerKind::lqg, false), level = run(flat, ControllerKind::lqg, false);
  ASSERT_FALSE(hill.metrics.fell);
  const double m_kg = s.wip.wheel_mass_kg + s.wip.body_mass_kg + s.wip.rider_mass_kg;
  const double climb_wh = m_kg * s.wip.gravity_mps2 * 200 * std::sin(std::atan(0.1)) / 3600;
  EXPECT_GT(hill.metrics.ride.energy_wh - level.metrics.ride.energy_wh, 0.2 * climb_wh);
  EXPECT_LT(hill.metrics.ride.energy_wh - level.metrics.ride.energy_wh, climb_wh);
}

TEST(Ride, ThePaperVehicleWithALeaningRiderTopsOutNearItsPushbackSpeed) {
  const auto r = ride("ride/paper_vehicle", ControllerKind::lqg);
  // 24 V, 20:1: no-load 13.3 km/h; the 0.8 duty pushback holds it about a fifth below.
  EXPECT_GT(r.metrics.ride.max_speed_kmh, 8);
  EXPECT_LT(r.metrics.ride.max_speed_kmh, 13.3);
  EXPECT_TRUE(std::isnan(r.metrics.ride.soc_end)) << "no battery on the paper's vehicle";
}

TEST(Ride, TheRideScenariosAreBuiltInAndTheRideGroupExpandsToThem) {
  const auto names = list_ride_scenarios();
  EXPECT_EQ(names.size(), 11u);
  EXPECT_EQ(expand_scenarios({"ride"}), names);
  EXPECT_EQ(expand_scenarios({"paper"}), list_scenarios());
  for (const auto& n : names) EXPECT_TRUE(load_scenario(n).riding()) << n;
  for (const auto& n : list_scenarios()) EXPECT_FALSE(load_scenario(n).riding()) << n;
}

TEST(Ride, AWheelImpulseSlowsTheWheelAndPitchesTheRiderForward) {
  auto s = load_scenario("ride/bump_at_speed");
  s.run.duration_s = 15.05; // the end of the 50 ms pulse
  const auto bumped = run(s, ControllerKind::amlfc, true);
  s.events.clear();
  const auto plain = run(s, ControllerKind::amlfc, true);
  const Sample& a = bumped.samples.back();
  const Sample& b = plain.samples.back();
  EXPECT_LT(a.v_mps, b.v_mps - 0.2); // 75 N s on the wheel: about 0.7 m/s off it at once
  EXPECT_GT(a.com_deg, b.com_deg);   // the wheel stops under the rider: forward pitch
}

TEST(Ride, ALongDescentOnAFullBatteryRegeneratesIntoTheHighVoltagePushback) {
  for (auto k : {ControllerKind::amlfc, ControllerKind::lqg}) {
    const auto r = ride("ride/long_descent_full_battery", k, true);
    EXPECT_FALSE(r.metrics.fell) << to_string(k);
    bool high = false;
    for (const auto& e : r.events)
      high = high || (e.what == std::string("pushback") &&
                      e.value == std::string(core::to_string(core::Reason::high_voltage)));
    EXPECT_TRUE(high) << to_string(k) << ": no high-voltage pushback";
    // What set it off: the pack's terminal voltage above 4.3 V per cell of the 20S pack, from
    // regeneration (the cells' energy falls on the descent).
    double peak_v = 0;
    for (const auto& row : r.samples) peak_v = std::max(peak_v, row.battery_v);
    EXPECT_GT(peak_v, 20 * 4.3) << to_string(k);
    EXPECT_GT(r.metrics.ride.soc_end, 0.99) << to_string(k);
  }
}

TEST(Ride, TheNewRidesAreRiddenByAmlfcAndTheLqg) {
  for (const char* name : {"ride/stop_and_go", "ride/rough_road"})
    for (auto k : {ControllerKind::amlfc, ControllerKind::lqg}) {
      const auto r = ride(name, k);
      EXPECT_FALSE(r.metrics.fell) << name << " " << to_string(k);
      EXPECT_GT(r.metrics.ride.max_speed_kmh, 24) << name << " " << to_string(k);
    }
}

TEST(Ride, ARoughRoadShakesThePitchAndAnotherSeedIsAnotherRoad) {
  auto s = load_scenario("ride/rough_road");
  const auto rough = run(s, ControllerKind::lqg, false);
  Scenario other = s;
  other.seed = s.seed + 1;
  const auto reseeded = run(other, ControllerKind::lqg, false);
  s.road.roughness_m = 0;
  const auto smooth = run(s, ControllerKind::lqg, false);
  EXPECT_GT(rough.metrics.ride.pitch_rmse_deg, 1.5 * smooth.metrics.ride.pitch_rmse_deg);
  EXPECT_NE(rough.metrics.ride.pitch_rmse_deg, reseeded.metrics.ride.pitch_rmse_deg);
  EXPECT_EQ(rough.metrics.ride.pitch_rmse_deg,
            run(load_scenario("ride/rough_road"), ControllerKind::lqg, false)
                .metrics.ride.pitch_rmse_deg); // the same seed, the same road
}

// The ride targets of the robust law at its defaults (docs/CONTROLLER.md#the-ride-targets; the
// whole table is tests/tools/ride_targets.py, the long check RideTargets.DISABLED_EveryRide...).
RunResult ride_with(const std::string& name, ControllerKind k, const std::vector<std::string>& sets) {
  auto s = load_scenario(name);
  for (const auto& a : sets) apply_override(s, a);
  return run(s, k, false);
}
const std::vector<std::string> kRobust = {"controller.law=robust"}; // its options at their defaults

TEST(RideTargets, RobustAmlfcRidesTheTwentyMinuteCommuteUnder8AOfRippleAnd90C) {
  const auto r = ride_with("ride/commute_20min", ControllerKind::amlfc, kRobust);
  ASSERT_FALSE(r.metrics.fell);
  EXPECT_LE(r.metrics.current_ripple_a, 8.0);        // measured 2.4 A
  EXPECT_LE(r.metrics.ride.peak_motor_temp_c, 90.0); // measured 54 C
  const auto lqg = ride("ride/commute_20min", ControllerKind::lqg);
  EXPECT_LE(r.metrics.ride.wh_per_km, 1.25 * lqg.metrics.ride.wh_per_km); // 23.6 against 23.5
  // the paper law, on the same ride, drifts into the cycle: what the defaults are for
  const auto paper = ride_with("ride/commute_20min", ControllerKind::amlfc, {"controller.law=paper"});
  EXPECT_GT(paper.metrics.current_ripple_a, 8.0); // measured 24.7 A
  EXPECT_GT(paper.metrics.ride.peak_motor_temp_c, 90.0);
}

TEST(RideTargets, RobustAmlfcClimbsTheHillAt1KhzQuietlyBelowTheFixedFuzzyAndAfsmcPitchRmse) {
  std::vector<std::string> sets = kRobust;
  sets.push_back("scenario.control_period_s=0.001");
  const auto a = ride_with("ride/hill_10pct", ControllerKind::amlfc, sets);
  ASSERT_FALSE(a.metrics.fell);
  EXPECT_LE(a.metrics.current_ripple_a, 8.0); // measured 2.6 A (the paper law falls here)
  EXPECT_LE(a.metrics.ride.peak_motor_temp_c, 90.0);
  // not below pid-tuned's: the PID tuned with ripple and heat in its cost rides at 0.041 deg
  for (auto k : {ControllerKind::fuzzy, ControllerKind::afsmc}) {
    const auto o = ride_with("ride/hill_10pct", k, sets);
    if (!o.metrics.fell) {
      EXPECT_LE(a.metrics.ride.pitch_rmse_deg, 1.1 * o.metrics.ride.pitch_rmse_deg) << to_string(k);
    }
  }
}

TEST(RideTargets, OnTheRoughRoadEveryControllerRipplesOver8AAndRobustAmlfcLessThanTheLqg) {
  // The road's ripple: the fair bar is the LQG's, not 8 A (docs/CONTROLLER.md#the-ride-targets).
  const auto a = ride_with("ride/rough_road", ControllerKind::amlfc, kRobust);
  const auto lqg = ride("ride/rough_road", ControllerKind::lqg);
  ASSERT_FALSE(a.metrics.fell);
  EXPECT_GT(lqg.metrics.current_ripple_a, 8.0); // measured 42.5 A
  EXPECT_GT(a.metrics.current_ripple_a, 8.0);   // measured 23.9 A
  EXPECT_LT(a.metrics.current_ripple_a, lqg.metrics.current_ripple_a);
  EXPECT_LE(a.metrics.ride.wh_per_km, 1.25 * lqg.metrics.ride.wh_per_km);
}

// Every ride at 200 Hz and 1 kHz against the targets: a minute or two of CPU, so not in `make
// test`; `make ride-targets` runs it. The misses it expects are the ones docs/CONTROLLER.md names.
TEST(RideTargets, DISABLED_EveryRideAtBothRatesMeetsTheTargetsButTheNamedMisses) {
  for (const auto& name : list_ride_scenarios()) {
    const bool expected_fall = name == "ride/paper_vehicle" || name == "ride/overspeed_ignoring_pushback";
    const auto lqg = ride(name, ControllerKind::lqg);
    for (const char* rate : {"scenario.control_period_s=0.005", "scenario.control_period_s=0.001"}) {
      std::vector<std::string> sets = kRobust;
      sets.push_back(rate);
      const auto a = ride_with(name, ControllerKind::amlfc, sets);
      if (expected_fall) {
        EXPECT_TRUE(a.metrics.fell) << name << " " << rate << ": fixed? update docs/CONTROLLER.md";
        continue;
      }
      ASSERT_FALSE(a.metrics.fell) << name << " " << rate;
      const double ripple_bar = name == "ride/rough_road" ? lqg.metrics.current_ripple_a : 8.0;
      EXPECT_LE(a.metrics.current_ripple_a, ripple_bar) << name << " " << rate;
      EXPECT_LE(a.metrics.ride.peak_motor_temp_c, 90.0) << name << " " << rate;
      const double lw = lqg.metrics.ride.wh_per_km; // negative on the descent: regenerating
      EXPECT_LE(a.metrics.ride.wh_per_km, lw > 0 ? 1.25 * lw : lw / 1.25) << name << " " << rate;
    }
  }
}

} // namespace
} // namespace amlfc::sim
