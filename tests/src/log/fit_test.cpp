// SPDX-License-Identifier: Apache-2.0
// The fit against logs the twin made itself (docs/LOGS.md, "Round trip"): a 300 s ride of steps
// and cruises, written as WheelLog's CSV at 5 Hz with rounding and sensor noise, is fitted back
// within 5 % on every parameter it identifies but the pack's resistance, which the current's noise
// biases low and is checked within -10 % / +5 %; on the euc preset and two other vehicles.

#include "log/fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "log/replay.hpp"
#include "log/twin_log.hpp"
#include "sim/overlay.hpp"
#include "sim/runner.hpp"

namespace amlfc::ridelog {
namespace {

const char* kProfile =
    "rider.speed_profile=[[0,0],[1,0],[8,12],[40,12],[45,20],[80,20],[86,28],[120,28],[125,16],"
    "[160,16],[166,24],[200,24],[205,8],[240,8],[247,22],[280,22],[290,0],[300,0]]";

sim::Scenario vehicle(const std::vector<std::string>& sets) {
  sim::Scenario s = sim::load_scenario("ride/cruise_25kmh");
  for (const auto& a : sets) sim::apply_override(s, a);
  return s;
}

void round_trip(const std::vector<std::string>& sets) {
  sim::Scenario truth = vehicle(sets);
  sim::apply_override(truth, "scenario.duration_s=300");
  sim::apply_override(truth, kProfile);
  sim::apply_override(truth, "rider.obeys_pushback=false");
  const sim::RunResult r = sim::run(truth, sim::parse_controller("lqg"), true);
  ASSERT_FALSE(r.metrics.fell);
  const RideLog log = parse_log(twin_wheellog_csv(r, truth.wip), "twin.csv");
  const LogSummary sum = summarise(log);
  FitOptions o;
  o.rider_kg = truth.wip.rider_mass_kg;
  // The fit starts from the plain preset: what it finds must come from the log.
  const sim::Scenario base = vehicle({});
  const FitResult f = fit_log(log, sum, base, o);
  const double want[] = {truth.wip.motor_ke_v_s_per_rad, truth.wip.motor_resistance_ohm, truth.battery.cells,
                         truth.battery.r_int_ohm, truth.wip.gear_friction_nm_s_per_rad};
  const char* keys[] = {"vehicle.motor_ke_v_s_per_rad", "vehicle.motor_resistance_ohm", "battery.cells",
                        "battery.r_int_ohm", "vehicle.gear_friction_nm_s_per_rad"};
  for (int k = 0; k < 5; ++k) {
    const FitParam* p = f.find(keys[k]);
    ASSERT_NE(p, nullptr);
    EXPECT_TRUE(p->identified) << keys[k] << ": " << p->why;
    if (k == 3) {
      // R_int's slope estimate is attenuated by the current's noise (docs/LOGS.md): it reads low,
      // by 7 % on the euc's own log since the rider's lean became second order (gentler steps).
      EXPECT_GE(p->value, 0.90 * want[k]) << keys[k] << ", sd " << p->sd;
      EXPECT_LE(p->value, 1.05 * want[k]) << keys[k] << ", sd " << p->sd;
      continue;
    }
    EXPECT_NEAR(p->value, want[k], 0.05 * want[k]) << keys[k] << ", sd " << p->sd;
  }
  for (const auto& p : f.params) {
    if (p.identified && p.key == "road.crr") {
      EXPECT_NEAR(p.value, truth.road.crr, 0.05 * truth.road.crr);
    }
  }
  // The overlay applied to the preset replays the held-out part better than the mean does.
  sim::Scenario fitted = base;
  sim::apply_overlay_text(fitted, overlay_toml(f, base), "fit.toml");
  const Validation v = validate_fit(log, sum, f, fitted, sim::parse_controller("lqg"));
  ASSERT_EQ(v.errors.size(), 3u);
  for (const auto& e : v.errors) EXPECT_LT(e.rms, e.naive_rms) << e.channel;
}

TEST(LogFit, TheEucPresetsOwnLogIsFittedWithinFivePercentAndRIntWithinTenPercentLow) { round_trip({}); }

TEST(LogFit, A16sWheelWithASlowerMotorIsFittedWithinFivePercentAndRIntWithinTenPercentLow) {
  round_trip({"vehicle.motor_ke_v_s_per_rad=0.9", "vehicle.motor_kt_nm_per_a=0.9",
              "vehicle.motor_resistance_ohm=0.15", "battery.cells=16", "battery.r_int_ohm=0.2",
              "vehicle.gear_friction_nm_s_per_rad=0.2"});
}

TEST(LogFit, A24sWheelWithAStrongerMotorIsFittedWithinFivePercentAndRIntWithinTenPercentLow) {
  round_trip({"vehicle.motor_ke_v_s_per_rad=1.4", "vehicle.motor_kt_nm_per_a=1.4",
              "vehicle.motor_resistance_ohm=0.3", "battery.cells=24", "battery.r_int_ohm=0.1",
              "vehicle.gear_friction_nm_s_per_rad=0.35"});
}

TEST(LogFit, ALogWithoutDutyLeavesTheMotorAtThePresetAndSaysWhy) {
  sim::Scenario truth = vehicle({"scenario.duration_s=300", kProfile, "rider.obeys_pushback=false"});
  const sim::RunResult r = sim::run(truth, sim::parse_controller("lqg"), true);
  TwinLogOptions t;
  t.pwm = false;
  t.phase_current = false;
  const RideLog log = parse_log(twin_wheellog_csv(r, truth.wip, t), "twin.csv");
  const FitResult f = fit_log(log, summarise(log), truth);
  const FitParam* ke = f.find("vehicle.motor_ke_v_s_per_rad");
  EXPECT_FALSE(ke->identified);
  EXPECT_EQ(ke->value, truth.wip.motor_ke_v_s_per_rad);
  EXPECT_NE(ke->why.find("no measured duty"), std::string::npos);
  EXPECT_TRUE(f.find("battery.r_int_ohm")->identified); // current and voltage still tell the pack
}

} // namespace
} // namespace amlfc::ridelog
