// amlfc fis fit's least squares (fisext/fit.hpp): on a system already in AMLFC's form it gives that
// system back, and on a smooth function the error shrinks as the sets multiply.
#include "fisext/fit.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "amlfc/core/fuzzy_system.hpp"
#include "io/io.hpp"

namespace amlfc::fisext {
namespace {

TEST(Fit, TheDefaultSystemComesBackWithTable1sOutputs) {
  const auto d = core::default_system<double>();
  auto sys = System::parse(fis::write_fll(fis::to_model(d)), "default.fll", true);
  const FitResult r = fit(sys, 5, 5);
  // The sets are placed as the default's are, so the singletons are the only unknowns: exact up to
  // fuzzylite's own tolerance (it drops activations below 1e-6).
  ASSERT_EQ(r.model.e.mfs.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_NEAR(r.model.e.mfs[k].center, d.e.mean[k], 1e-12);
    EXPECT_NEAR(r.model.e.mfs[k].sigma * std::sqrt(2.0), d.e.width[k], 1e-12);
    EXPECT_NEAR(r.model.de.mfs[k].center, d.de.mean[k], 1e-12);
    EXPECT_NEAR(r.model.de.mfs[k].sigma * std::sqrt(2.0), d.de.width[k], 1e-12);
  }
  for (std::size_t i = 0; i < 5; ++i)
    for (std::size_t j = 0; j < 5; ++j)
      EXPECT_NEAR(r.model.u.mfs[i * 5 + j].value, d.out[i][j], 1e-5) << i << j;
  EXPECT_LT(r.rms, 1e-5);
  EXPECT_LT(r.max_abs, 1e-5);
  EXPECT_EQ(r.skipped, 0u);
  EXPECT_EQ(r.points, 201u * 201u);
}

TEST(Fit, ASmoothSurfaceIsApproximatedBetterWithMoreSets) {
  // A first-order Takagi-Sugeno file: two planes blended along input a, a curved surface that no
  // finite set of Gaussians reproduces exactly.
  const char* text = R"(Engine: planes
InputVariable: a
  enabled: true
  range: -4 4
  lock-range: false
  term: low Ramp 4 -4
  term: high Ramp -4 4
InputVariable: b
  enabled: true
  range: -10 10
  lock-range: false
  term: any Triangle -30 0 30
OutputVariable: y
  enabled: true
  range: -2 2
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  default: nan
  lock-previous: false
  term: p1 Linear 0.1 -0.02 0.3
  term: p2 Linear -0.2 0.05 -0.1
RuleBlock: r
  enabled: true
  conjunction: AlgebraicProduct
  disjunction: Maximum
  implication: none
  activation: General
  rule: if a is low and b is any then y is p1
  rule: if a is high and b is any then y is p2
)";
  auto sys = System::parse(text, "planes.fll", true);
  double previous = 1e9;
  for (std::size_t n : {2u, 3u, 5u, 9u}) {
    const FitResult r = fit(sys, n, n);
    EXPECT_LT(r.rms, previous) << n;
    EXPECT_LE(r.rms, r.max_abs);
    previous = r.rms;
  }
  EXPECT_LT(previous, 0.01);
  EXPECT_THROW(fit(sys, 1, 5), io::InputError);
  EXPECT_THROW(fit(sys, 5, 10), io::InputError);
}

} // namespace
} // namespace amlfc::fisext
