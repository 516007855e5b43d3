// SPDX-License-Identifier: Apache-2.0
// A build of AMLFC without the robust law (AMLFC_WITHOUT_ROBUST_LAW; no build of the tree leaves it
// out today): its default law is then the paper's, law = robust is invalid, and the paper law runs
// as in the host's build.
#define AMLFC_WITHOUT_ROBUST_LAW
#include "amlfc/core/amlfc.hpp"

#include <gtest/gtest.h>

namespace amlfc::core {
namespace {

static_assert(!kHasRobustLaw);

TEST(AmlfcWithoutRobustLaw, OnlyThePaperLawIsValid) {
  auto p = default_amlfc_params<float>();
  EXPECT_EQ(p.law, AdaptLaw::paper);
  EXPECT_TRUE(valid_params(p));
  p.law = AdaptLaw::robust;
  EXPECT_FALSE(valid_params(p));
}

TEST(AmlfcWithoutRobustLaw, ThePaperLawAdaptsAsOnTheHost) {
  const auto p = default_amlfc_params<double>();
  auto st = initial_state(p);
  AmlfcTelemetry<double, 5, 5> tel;
  step(p, st, 0.8, 3.0, &tel); // Theorem 1 asks for about 44: the cap
  EXPECT_EQ(tel.limit, RateLimit::cap);
  EXPECT_TRUE(tel.applied);
  EXPECT_FALSE(st.sys == p.initial);
}

} // namespace
} // namespace amlfc::core
