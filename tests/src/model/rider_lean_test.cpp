// SPDX-License-Identifier: Apache-2.0
// The rider's lean (docs/RIDING.md): the steady lean against its defining relation, the delay, the
// bounds, the rate and acceleration limits step by step, the second-order lean against its analytic
// step response, and the obeying and the ignoring rider under pushback.

#include "model/rider_lean.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace amlfc::model {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

TEST(SteadyLean, IsAtanOfAOverGWithoutWheelOrRoad) {
  const LeanPlant bare{80, 0, 9.81};
  for (double a : {-3.0, -0.5, 0.0, 1.0, 2.0})
    EXPECT_NEAR(steady_lean_rad(bare, a, 0), std::atan(a / 9.81), 1e-14) << a;
}

TEST(SteadyLean, SatisfiesTheSteadyRelation) {
  // m l (g sin psi - a cos psi) = a I - M_road, for the euc's figures.
  const LeanPlant euc{82.6, 23.2, 9.81};
  for (double a : {-2.5, 0.0, 0.7, 2.0})
    for (double m : {-40.0, -5.0, 0.0, 10.0}) {
      const double psi = steady_lean_rad(euc, a, m);
      EXPECT_NEAR(82.6 * (9.81 * std::sin(psi) - a * std::cos(psi)), a * 23.2 - m, 1e-9) << a << " " << m;
    }
  // Holding speed against drag (a moment pitching back) takes a forward lean.
  EXPECT_GT(steady_lean_rad(euc, 0, -10), 0);
}

RiderLeanParams cruise(double kmh) {
  RiderLeanParams p;
  p.speed_profile = {{0, kmh}};
  return p;
}

TEST(RiderLean, ReactsAfterTheReactionTime) {
  const LeanPlant bare{80, 0, 9.81};
  RiderLeanParams p = cruise(20);
  p.accel_mps2 = 2;
  RiderLean rider(p, bare);
  const double dt = 0.005;
  for (int k = 1; k <= 100; ++k) {
    const Lean l = rider.step(dt, {0, 0, 0});
    EXPECT_NEAR(l.lean_cmd_rad, std::atan(2 / 9.81), 1e-12); // wants a_accel at once
    if (k * dt < 0.2 + 1e-9) {                               // wanted at 0.005 s, acted on from 0.205 s
      EXPECT_EQ(l.lean_rad, 0) << "t " << k * dt;
      EXPECT_EQ(l.lean_rate_rps, 0);
    } else {
      EXPECT_GT(l.lean_rad, 0) << "t " << k * dt;
    }
  }
}

TEST(RiderLean, TheLeanIsRateLimitedAndBounded) {
  RiderLeanParams p = cruise(100);
  p.accel_mps2 = 5; // atan(5 / 9.81) = 27 deg: beyond the 20 deg bound
  p.reaction_s = 0;
  p.lean_tau_s = 0.02;          // fast enough that the rate limit sets the pace
  p.lean_accel_max_dps2 = 5000; // 15 deg/s within 3 ms
  RiderLean rider(p, LeanPlant{80, 0, 9.81});
  double prev = 0;
  for (int k = 0; k < 400; ++k) {
    const Lean l = rider.step(0.005, {0, 0, 0});
    EXPECT_LE(std::abs(l.lean_rate_rps), 15 * kDeg + 1e-12);
    EXPECT_NEAR(l.lean_rad - prev, l.lean_rate_rps * 0.005, 1e-15);
    EXPECT_LE(l.lean_rad, 20 * kDeg + 1e-12);
    prev = l.lean_rad;
  }
  EXPECT_NEAR(prev, 20 * kDeg, 1e-9); // 15 deg/s reaches 20 deg in 1.33 s of the 2
}

TEST(RiderLean, BrakesHarderThanItAccelerates) {
  RiderLeanParams p = cruise(0);
  p.reaction_s = 0;
  p.lean_rate_max_dps = 1e2;
  RiderLean rider(p, LeanPlant{80, 0, 9.81});
  const Lean l = rider.step(0.5, {10, 0, 0}); // 36 km/h, target 0: a_d = -8 m/s^2 clamped to -a_brake
  ASSERT_GT(p.brake_mps2, p.accel_mps2);      // the defaults: a stop can be firmer than the riding
  EXPECT_NEAR(l.lean_cmd_rad, std::atan(-p.brake_mps2 / 9.81), 1e-12);
}

TEST(RiderLean, AimsAtTheSpeedProfilePreviewAhead) {
  for (const double preview_s : {0.0, 1.2, 3.0}) {
    RiderLeanParams p;
    p.speed_profile = {{0, 0}, {10, 36}}; // 1 m/s more every second
    p.preview_s = preview_s;
    RiderLean rider(p, LeanPlant{80, 0, 9.81});
    Lean l;
    for (int k = 0; k < 500; ++k) l = rider.step(0.01, {0, 0, 0});
    EXPECT_NEAR(l.v_target_mps, 5 + preview_s, 1e-9) << preview_s; // the profile at 5 s + preview
  }
}

TEST(RiderLean, TheLeanIsTheCriticallyDampedStepResponse) {
  RiderLeanParams p = cruise(3.6); // 1 m/s from rest: a_d = 0.8 m/s^2, psi_d = 4.66 deg held
  p.reaction_s = 0;
  p.lean_rate_max_dps = 200;    // not binding (the peak rate is A / (e tau) = 11 deg/s)
  p.lean_accel_max_dps2 = 5000; // nor this (the largest is A / tau^2 = 207 deg/s^2, at the start)
  RiderLean rider(p, LeanPlant{80, 0, 9.81});
  const double a = std::atan(0.8 / 9.81), tau = p.lean_tau_s, dt = 0.005;
  double prev = 0;
  for (int k = 1; k <= 200; ++k) {
    const Lean l = rider.step(dt, {0, 0, 0});
    const double t = k * dt;
    // phi(t) = A (1 - (1 + t/tau) exp(-t/tau)), phi'(t) = A t / tau^2 exp(-t/tau).
    EXPECT_NEAR(l.lean_rad, a * (1 - (1 + t / tau) * std::exp(-t / tau)), 1e-12) << t;
    EXPECT_NEAR(rider.lean_rate_rps(), a * t / (tau * tau) * std::exp(-t / tau), 1e-10) << t;
    EXPECT_NEAR(l.lean_rate_rps, (l.lean_rad - prev) / dt, 1e-12); // the step's mean rate
    prev = l.lean_rad;
  }
}

TEST(RiderLean, TheLeanRateNeverJumps) {
  // Full acceleration from rest, then full braking from 36 km/h: psi_d jumps by 20 and then by
  // 37 deg. With the defaults the rate changes by at most lean_accel_max dt per step, and so does
  // the step's mean rate the plant sees.
  RiderLeanParams p = cruise(100);
  p.accel_mps2 = 5;
  p.brake_mps2 = 3;
  RiderLean rider(p, LeanPlant{80, 0, 9.81});
  const double dt = 0.001, max_dv = p.lean_accel_max_dps2 * kDeg * dt;
  double prev_mean = 0, prev_rate = 0, largest = 0;
  for (int k = 0; k < 6000; ++k) {
    const Lean l = rider.step(dt, {k < 3000 ? 0.0 : 60.0, 0, 0}); // v jumps past the target at 3 s
    EXPECT_LE(std::abs(rider.lean_rate_rps() - prev_rate), max_dv * (1 + 1e-9)) << k;
    EXPECT_LE(std::abs(l.lean_rate_rps - prev_mean), max_dv * (1 + 1e-9)) << k;
    EXPECT_LE(std::abs(l.lean_rate_rps), 15 * kDeg + 1e-12);
    largest = std::max(largest, std::abs(l.lean_rate_rps - prev_mean));
    prev_mean = l.lean_rate_rps;
    prev_rate = rider.lean_rate_rps();
  }
  EXPECT_GT(largest, 0.9 * max_dv);        // the bound was reached: the test could fail
  EXPECT_LT(rider.lean_rad(), -10 * kDeg); // it did brake
}

TEST(RiderLean, AnObeyingRiderSlowsUnderPushbackAndAnIgnoringOneDoesNot) {
  RiderLeanParams p = cruise(60);
  RiderLean obeying(p, LeanPlant{80, 0, 9.81});
  p.obeys_pushback = false;
  RiderLean ignoring(p, LeanPlant{80, 0, 9.81});
  EXPECT_TRUE(std::isinf(obeying.speed_cap_mps()));
  Lean a, b;
  for (int k = 0; k < 200; ++k) { // 2 s at 11 m/s (39.6 km/h) with the nose 3 deg up
    a = obeying.step(0.01, {11, -3, 0});
    b = ignoring.step(0.01, {11, -3, 0});
  }
  // The obeying rider takes the speed at the first warning and lowers it 2 km/h per s.
  EXPECT_NEAR(a.v_target_mps * 3.6, 39.6 - 4, 1e-9);
  EXPECT_LT(a.lean_cmd_rad, 0); // so it brakes, though the profile still says 60 km/h
  EXPECT_NEAR(b.v_target_mps * 3.6, 60, 1e-9);
  for (int k = 0; k < 100; ++k) a = obeying.step(0.01, {10, -0.5, 0}); // below 1 deg: the cap holds
  EXPECT_NEAR(a.v_target_mps * 3.6, 35.6, 1e-9);
  obeying.reset();
  EXPECT_TRUE(std::isinf(obeying.speed_cap_mps()));
}

} // namespace
} // namespace amlfc::model
