// SPDX-License-Identifier: Apache-2.0
// A chain's configuration on the wire (link/config.hpp): what the host sends is what the target
// runs, for every controller of every built-in scenario, and what the link cannot carry is
// refused before a run rather than replaced by the target's defaults.
#include "amlfc/link/config.hpp"

#include <gtest/gtest.h>

#include "amlfc/link/target.hpp"
#include "pil/pil.hpp"
#include "sim/controllers.hpp"
#include "sim/scenario.hpp"

using namespace amlfc;

namespace {

/// What the target reads from a sample, as the chain's input: the codes in units, rider on.
core::ChainInput<float> chain_input(const link::LinkSetup& l, const link::SampleMsg& sample) {
  core::ChainInput<float> in;
  in.theta_deg = core::to_units(l.tilt, sample.tilt_counts);
  in.rate_dps = core::to_units(l.gyro, sample.gyro_counts);
  in.tilt_counts = sample.tilt_counts;
  in.gyro_counts = sample.gyro_counts;
  in.rider_present = true;
  return in;
}

TEST(LinkConfig, EveryScenarioAndControllerSurvivesTheTripAsItsFloatCopy) {
  for (const auto& name : sim::list_scenarios()) {
    const auto s = sim::load_scenario(name);
    for (const auto kind : sim::all_controllers()) {
      const auto c = core::convert_config<float>(sim::chain_setup(s, kind).config);
      const link::ConfigMsg m = pil::make_config(s, kind);
      EXPECT_TRUE(link::chain_config(m) == c) << name << " " << sim::to_string(kind);
      EXPECT_EQ(link::not_carried(c), nullptr) << name << " " << sim::to_string(kind);
      // And byte for byte through the frame encoding.
      std::array<std::uint8_t, link::kMaxFrame> buf{};
      const std::size_t n = link::encode(m, 1, std::span<std::uint8_t>(buf));
      link::Decoder d;
      link::ConfigMsg back{};
      bool got = false;
      for (std::size_t i = 0; i < n; ++i)
        d.push(buf[i], [&](const link::Frame& f) { got = link::decode(f.payload, back); });
      ASSERT_TRUE(got);
      EXPECT_TRUE(link::chain_config(back) == c) << name << " " << sim::to_string(kind);
    }
  }
}

TEST(LinkConfig, AnExternalControllerIsNotCarriedAndPilRefusesIt) {
  const auto s = sim::load_scenario("balance");
  const auto c = core::convert_config<float>(sim::chain_setup(s, sim::ControllerKind::fis).config);
  ASSERT_NE(link::not_carried(c), nullptr);
  EXPECT_NE(std::string(link::not_carried(c)).find("external controller"), std::string::npos);
  EXPECT_THROW(pil::make_config(s, sim::ControllerKind::fis), pil::LinkError);
}

TEST(LinkConfig, LinkSetupCarriesTheScenariosConverters) {
  auto s = sim::load_scenario("balance");
  s.sensors.inclinometer_range_deg = 30;
  s.sensors.gyro_range_dps = 250;
  s.sensors.adc_bits = 10;
  const auto l = link::link_setup(pil::make_config(s, sim::ControllerKind::amlfc));
  EXPECT_EQ(l.tilt.lo, -30.0f);
  EXPECT_EQ(l.tilt.hi, 30.0f);
  EXPECT_EQ(l.gyro.hi, 250.0f);
  EXPECT_EQ(l.tilt.bits, 10);
  EXPECT_EQ(l.gyro.bits, 10);
  EXPECT_TRUE(link::valid(l));
}

TEST(LinkConfig, WhatTheLinkCannotCarryIsRefusedWithItsName) {
  auto s = sim::load_scenario("balance");
  s.amlfc.e_bounds.width_max *= 2;
  try {
    pil::make_config(s, sim::ControllerKind::amlfc);
    FAIL() << "a set bound the link does not carry was accepted";
  } catch (const pil::LinkError& e) {
    EXPECT_NE(std::string(e.what()).find("set bounds"), std::string::npos) << e.what();
  }
  // The controllers that do not use AMLFC's bounds still run on the target.
  for (const auto kind : {sim::ControllerKind::pid, sim::ControllerKind::fuzzy, sim::ControllerKind::afsmc,
                          sim::ControllerKind::lqg})
    EXPECT_NO_THROW(pil::make_config(s, kind)) << sim::to_string(kind);
  s = sim::load_scenario("balance");
  s.amlfc.initial.e.width[2] *= 1.5; // the fixed controller runs AMLFC's initial sets
  EXPECT_THROW(pil::make_config(s, sim::ControllerKind::fuzzy), pil::LinkError);
  EXPECT_NO_THROW(pil::make_config(s, sim::ControllerKind::pid));
}

TEST(LinkConfig, TheRobustLawAndEachOfItsOptionsSurviveTheTrip) {
  auto s = sim::load_scenario("balance");
  s.amlfc.law = core::AdaptLaw::robust;
  // Each option a value of its own, so that two swapped on the wire would show.
  s.amlfc.robust.sigma_per_s = 0.2;
  s.amlfc.robust.emod_per_deg_s = 0.03;
  s.amlfc.robust.dead_zone_deg = 0.05;
  s.amlfc.robust.normalise = 7;
  s.amlfc.robust.slope_max = 3;
  s.amlfc.robust.rate_period_s = 0.005;
  const auto c = core::convert_config<float>(sim::chain_setup(s, sim::ControllerKind::amlfc).config);
  ASSERT_EQ(c.amlfc.law, core::AdaptLaw::robust);
  const link::ConfigMsg m = link::to_config(c, link::LinkSetup{}); // the wire carries slope_max
  EXPECT_EQ(m.law, static_cast<std::uint8_t>(core::AdaptLaw::robust));
  std::array<std::uint8_t, link::kMaxFrame> buf{};
  const std::size_t n = link::encode(m, 1, std::span<std::uint8_t>(buf));
  link::Decoder d;
  link::ConfigMsg back{};
  bool got = false;
  for (std::size_t i = 0; i < n; ++i)
    d.push(buf[i], [&](const link::Frame& f) { got = link::decode(f.payload, back); });
  ASSERT_TRUE(got);
  const auto b = link::chain_config(back);
  EXPECT_EQ(b.amlfc.law, core::AdaptLaw::robust);
  EXPECT_EQ(b.amlfc.robust.sigma_per_s, 0.2f);
  EXPECT_EQ(b.amlfc.robust.emod_per_deg_s, 0.03f);
  EXPECT_EQ(b.amlfc.robust.dead_zone_deg, 0.05f);
  EXPECT_EQ(b.amlfc.robust.normalise, 7.0f);
  EXPECT_EQ(b.amlfc.robust.slope_max, 3.0f);
  EXPECT_EQ(b.amlfc.robust.rate_period_s, 0.005f);
  EXPECT_TRUE(b == c);
  // The firmware runs the robust law without its slope bound: that one option is refused by name.
  ASSERT_NE(link::not_carried(c), nullptr);
  EXPECT_NE(std::string(link::not_carried(c)).find("slope_max"), std::string::npos) << link::not_carried(c);
  EXPECT_THROW(pil::make_config(s, sim::ControllerKind::amlfc), pil::LinkError);
  s.amlfc.robust.slope_max = 0;
  EXPECT_EQ(
      link::not_carried(core::convert_config<float>(sim::chain_setup(s, sim::ControllerKind::amlfc).config)),
      nullptr);
  EXPECT_EQ(pil::make_config(s, sim::ControllerKind::amlfc).sigma_per_s, 0.2f);
  // The paper law with the robust options set (unused, the slope bound's too) is carried as it is.
  s.amlfc.robust.slope_max = 3;
  s.amlfc.law = core::AdaptLaw::paper;
  const auto p = core::convert_config<float>(sim::chain_setup(s, sim::ControllerKind::amlfc).config);
  EXPECT_EQ(link::not_carried(p), nullptr);
  EXPECT_EQ(link::chain_config(pil::make_config(s, sim::ControllerKind::amlfc)).amlfc.law,
            core::AdaptLaw::paper);
}

TEST(LinkConfig, TargetRefusesALawItDoesNotKnowAndOptionsOutOfRange) {
  const auto s = sim::load_scenario("balance");
  link::ConfigMsg m = pil::make_config(s, sim::ControllerKind::amlfc);
  link::TargetController<float> target;
  m.law = 7;
  EXPECT_EQ(target.configure(m), link::AckResult::bad_config);
  m.law = static_cast<std::uint8_t>(core::AdaptLaw::robust);
  m.sigma_per_s = 101; // [0, 100]
  EXPECT_EQ(target.configure(m), link::AckResult::bad_config);
  m.sigma_per_s = 0.2f;
  m.rate_period_s = NAN;
  EXPECT_EQ(target.configure(m), link::AckResult::bad_config);
  m.rate_period_s = 0.005f;
  EXPECT_EQ(target.configure(m), link::AckResult::ok);
  EXPECT_TRUE(target.configured());
}

TEST(LinkConfig, TargetRunsTheRobustLawAsTheChainTheMessageDescribes) {
  // The robust law's leakage moves the sets every step: the target's sets and the chain's stay
  // equal, and differ from the paper law's run of the same samples.
  auto s = sim::load_scenario("balance");
  s.amlfc.law = core::AdaptLaw::robust;
  s.amlfc.robust.sigma_per_s = 0.2;
  s.amlfc.robust.rate_period_s = 0.005;
  const link::ConfigMsg m = pil::make_config(s, sim::ControllerKind::amlfc);
  link::ConfigMsg paper = m;
  paper.law = static_cast<std::uint8_t>(core::AdaptLaw::paper);
  link::TargetController<float> target, target_paper;
  ASSERT_EQ(target.configure(m), link::AckResult::ok);
  ASSERT_EQ(target_paper.configure(paper), link::AckResult::ok);
  core::ControlChain<float> chain;
  ASSERT_EQ(chain.configure(link::chain_config(m)), core::ChainResult::ok);
  link::SampleMsg sample{};
  sample.tilt_counts = 2048 + 40;
  sample.gyro_counts = 2048 - 10;
  sample.flags = link::kRiderPresent;
  const auto l = link::link_setup(m);
  bool parted = false;
  for (int k = 0; k < 50; ++k) {
    link::TelemetryMsg t{}, tp{};
    target.step(sample, t);
    target_paper.step(sample, tp);
    const auto r = chain.step(chain_input(l, sample));
    ASSERT_EQ(t.u, r.u.u) << k;
    ASSERT_EQ(t.e_mean[0], chain.sets()->e.mean[0]) << k;
    ASSERT_EQ(t.de_width[1], chain.sets()->de.width[1]) << k;
    parted = parted || t.e_mean != tp.e_mean || t.e_width != tp.e_width;
  }
  EXPECT_TRUE(parted) << "the robust law ran as the paper law";
}

TEST(LinkConfig, TargetRunsTheChainTheMessageDescribes) {
  // The target's controller and a chain configured from the same message step alike.
  const auto s = sim::load_scenario("balance");
  const link::ConfigMsg m = pil::make_config(s, sim::ControllerKind::amlfc);
  link::TargetController<float> target;
  ASSERT_EQ(target.configure(m), link::AckResult::ok);
  core::ControlChain<float> chain;
  ASSERT_EQ(chain.configure(link::chain_config(m)), core::ChainResult::ok);
  link::SampleMsg sample{};
  sample.tilt_counts = 2048 + 40;
  sample.gyro_counts = 2048 - 10;
  sample.flags = link::kRiderPresent;
  const auto l = link::link_setup(m);
  for (int k = 0; k < 50; ++k) {
    link::TelemetryMsg t{};
    target.step(sample, t);
    const auto r = chain.step(chain_input(l, sample));
    ASSERT_EQ(t.u, r.u.u) << k;
    ASSERT_EQ(t.duty_cmd, r.safety.duty) << k;
    ASSERT_EQ(t.pwm_reg, r.pwm.reg) << k;
  }
}

} // namespace
