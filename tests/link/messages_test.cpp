// SPDX-License-Identifier: Apache-2.0
// The link's messages: every field of each crosses the link, and every type has one length.
#include "amlfc/link/messages.hpp"

#include <gtest/gtest.h>

#include <span>
#include <type_traits>

#include "amlfc/link/config.hpp"
#include "link/frame_support.hpp"

using namespace amlfc;
using namespace amlfc::link;
using namespace amlfc::link::testing;

TEST(Messages, TheSupervisorFrameCarriesEveryThresholdAndTheTelemetryItsState) {
  SupervisorMsg c{};
  // Every threshold a distinct value, none the default: a field the link forgot stays default.
  float v = 0.5f;
  core::for_each_param(c.p, c.p, [&v](auto& x, auto&) {
    using X = std::remove_cvref_t<decltype(x)>;
    x = static_cast<X>(v);
    v += 1.25f;
  });
  Collected k;
  k.feed(frame(c, 3));
  ASSERT_EQ(k.payloads.size(), 1u);
  SupervisorMsg back{};
  ASSERT_TRUE(decode(std::span<const std::uint8_t>(k.payloads[0]), back));
  int fields = 0;
  core::for_each_param(back.p, c.p, [&fields](const auto& got, const auto& sent) {
    EXPECT_EQ(got, sent) << "field " << fields;
    ++fields;
  });
  EXPECT_EQ(fields, 52); // every field of core::SupervisorParams
  EXPECT_EQ(sizeof(core::SupervisorParams<float>), 52 * sizeof(float)); // none left out of the list

  TelemetryMsg t{};
  t.safety = static_cast<std::uint8_t>(core::SafetyState::fault);
  t.fault = static_cast<std::uint8_t>(core::Fault::sensor_stuck);
  t.blocked = static_cast<std::uint8_t>(core::Fault::not_level);
  t.ref_offset_deg = -2.75f;
  t.warning = static_cast<std::uint8_t>(core::Reason::low_voltage);
  t.pushback_reason = static_cast<std::uint8_t>(core::Reason::speed);
  t.mode = static_cast<std::uint8_t>(core::Mode::tilt_lost);
  t.mode_fault = static_cast<std::uint8_t>(core::Fault::sensor_stuck);
  Collected k2;
  k2.feed(frame(t, 4));
  TelemetryMsg t2{};
  ASSERT_TRUE(decode(std::span<const std::uint8_t>(k2.payloads.at(0)), t2));
  EXPECT_EQ(t2.safety, t.safety);
  EXPECT_EQ(t2.fault, t.fault);
  EXPECT_EQ(t2.blocked, t.blocked);
  EXPECT_EQ(t2.ref_offset_deg, t.ref_offset_deg);
  EXPECT_EQ(t2.warning, t.warning);
  EXPECT_EQ(t2.pushback_reason, t.pushback_reason);
  EXPECT_EQ(t2.mode, t.mode);
  EXPECT_EQ(t2.mode_fault, t.mode_fault);
}

TEST(Messages, AConfigByDefaultAsksForTheCoresDefaultLawAndOptions) {
  // The VESC package configures itself from ConfigMsg{} when no host sends one.
  const ConfigMsg m{};
  const core::AmlfcParams<float> p = core::default_amlfc_params<float>();
  EXPECT_EQ(m.law, static_cast<std::uint8_t>(p.law));
  const core::ChainConfig<float> c = chain_config(m);
  EXPECT_EQ(c.amlfc.law, p.law);
  EXPECT_TRUE(c.amlfc.robust == p.robust);
}

TEST(Messages, EveryTypeHasOneLengthThatFitsTheLengthByte) {
  for (int type = 0; type < 256; ++type) {
    const int n = payload_length(static_cast<std::uint8_t>(type));
    EXPECT_LE(n, static_cast<int>(kMaxPayload)) << type;
  }
  EXPECT_EQ(payload_length(static_cast<std::uint8_t>(FrameType::sample)), 37);             // 2+2+1 + 8 floats
  EXPECT_EQ(payload_length(static_cast<std::uint8_t>(FrameType::supervisor)), 2 + 51 * 4); // u16 + floats
  EXPECT_EQ(payload_length(static_cast<std::uint8_t>(FrameType::lqg_block)), 109);
  // version 5's 78 bytes, then the law (one byte) and the robust law's six options
  EXPECT_EQ(payload_length(static_cast<std::uint8_t>(FrameType::config)), 78 + 1 + 6 * 4);
  EXPECT_EQ(payload_length(0x7F), -1);
}
