#include <gtest/gtest.h>
#include "amlfc/core/amlfc.hpp"
TEST(Smoke, DefaultSystemIsZeroAtOrigin) {
  auto s = amlfc::core::default_system<double>();
  EXPECT_NEAR(amlfc::core::evaluate(s, 0.0, 0.0).u, 0.0, 1e-15);
}
