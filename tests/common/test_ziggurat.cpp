// The ziggurat normal draws: seeded and reproducible, and N(0, 1) to within statistical bounds
// (moments, the CDF at several points, the tail beyond the ziggurat's base).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fleetform/common/ziggurat.hpp"

namespace fleetform {
namespace {

TEST(Ziggurat, SameSeedSameDrawsOtherSeedOthers) {
  Rng a(11), b(11), c(12);
  int same_as_other_seed = 0;
  for (int i = 0; i < 10000; ++i) {
    const double x = ziggurat_normal(a);
    EXPECT_EQ(x, ziggurat_normal(b));
    same_as_other_seed += x == ziggurat_normal(c);
  }
  EXPECT_EQ(same_as_other_seed, 0);
}

TEST(Ziggurat, MomentsCdfAndTailOfAStandardNormal) {
  Rng rng(2024);
  const int n = 1000000;
  const std::vector<double> points{-3.0, -2.0, -1.0, -0.5, 0.0, 0.3, 1.0, 2.0, 3.0};
  std::vector<int> below(points.size(), 0);
  double sum = 0.0, sum2 = 0.0, sum3 = 0.0, sum4 = 0.0;
  int tail = 0;  // |x| > 3.6541528853610088, the ziggurat's own tail branch
  for (int i = 0; i < n; ++i) {
    const double x = ziggurat_normal(rng);
    ASSERT_TRUE(std::isfinite(x));
    sum += x;
    sum2 += x * x;
    sum3 += x * x * x;
    sum4 += x * x * x * x;
    tail += std::abs(x) > 3.6541528853610088;
    for (std::size_t k = 0; k < points.size(); ++k) below[k] += x < points[k];
  }
  // Five standard errors of each estimate (of N(0, 1): var x = 1, var x^2 = 2, var x^3 = 15,
  // var x^4 = 96).
  const double se = 1.0 / std::sqrt(static_cast<double>(n));
  EXPECT_NEAR(sum / n, 0.0, 5.0 * se);
  EXPECT_NEAR(sum2 / n, 1.0, 5.0 * std::sqrt(2.0) * se);
  EXPECT_NEAR(sum3 / n, 0.0, 5.0 * std::sqrt(15.0) * se);
  EXPECT_NEAR(sum4 / n, 3.0, 5.0 * std::sqrt(96.0) * se);
  for (std::size_t k = 0; k < points.size(); ++k) {
    const double p = 0.5 * std::erfc(-points[k] / std::sqrt(2.0));
    EXPECT_NEAR(static_cast<double>(below[k]) / n, p, 5.0 * std::sqrt(p * (1.0 - p)) * se)
        << "P(x < " << points[k] << ")";
  }
  const double p_tail = std::erfc(3.6541528853610088 / std::sqrt(2.0));  // two-sided
  EXPECT_NEAR(tail, p_tail * n, 5.0 * std::sqrt(p_tail * n));
}

}  // namespace
}  // namespace fleetform
