// Chi-square quantiles against table values (e.g. NIST/SEMATECH e-Handbook, 1.3.6.7.4).
#include <gtest/gtest.h>

#include <cmath>

#include "fleetform/slam/chi2.hpp"

namespace fleetform::slam {
namespace {

TEST(Chi2, QuantilesMatchTables) {
  EXPECT_NEAR(chi2_quantile(0.975, 3), 9.348, 1e-3);
  EXPECT_NEAR(chi2_quantile(0.025, 3), 0.216, 1e-3);
  EXPECT_NEAR(chi2_quantile(0.025, 90), 65.647, 1e-3);
  EXPECT_NEAR(chi2_quantile(0.975, 90), 118.136, 1e-3);
  EXPECT_NEAR(chi2_quantile(0.99, 2), 9.210, 1e-3);
  EXPECT_NEAR(chi2_quantile(0.95, 1), 3.841, 1e-3);
  EXPECT_NEAR(chi2_quantile(0.05, 10), 3.940, 1e-3);
  EXPECT_NEAR(chi2_quantile(0.999, 100), 149.449, 1e-3);
}

TEST(Chi2, TwoDofHasAClosedForm) {
  // chi2(2) is exponential with mean 2: F(x) = 1 - exp(-x/2), q(p) = -2 ln(1 - p).
  for (double p : {1e-6, 0.01, 0.3, 0.5, 0.9, 0.999999}) {
    EXPECT_NEAR(chi2_quantile(p, 2), -2.0 * std::log1p(-p), 1e-9 * (1.0 - 2.0 * std::log1p(-p)));
    EXPECT_NEAR(chi2_cdf(-2.0 * std::log1p(-p), 2), p, 1e-13);
  }
}

TEST(Chi2, QuantileInvertsTheCdf) {
  for (double dof : {0.5, 1.0, 3.0, 7.5, 90.0, 3000.0}) {
    for (double p : {0.001, 0.025, 0.5, 0.975, 0.999}) {
      EXPECT_NEAR(chi2_cdf(chi2_quantile(p, dof), dof), p, 1e-10) << dof << " " << p;
    }
  }
}

TEST(Chi2, NormalQuantile) {
  EXPECT_NEAR(normal_quantile(0.975), 1.959963985, 1e-8);
  EXPECT_NEAR(normal_quantile(0.5), 0.0, 1e-12);
  EXPECT_NEAR(normal_quantile(0.001), -3.090232306, 1e-8);
}

TEST(Chi2, AverageNeesBandOfThirtyRuns) {
  // docs/design.md §5.6: 30 runs, 3-dof pose -> [2.19, 3.94].
  const NeesBand band = average_nees_band(3, 30);
  EXPECT_NEAR(band.lower, 65.647 / 30.0, 1e-4);
  EXPECT_NEAR(band.upper, 118.136 / 30.0, 1e-4);
}

}  // namespace
}  // namespace fleetform::slam
