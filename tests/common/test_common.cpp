#include <gtest/gtest.h>

#include <cmath>

#include "fleetform/common/rng.hpp"
#include "fleetform/common/types.hpp"

TEST(WrapAngle, MapsIntoHalfOpenInterval) {
  using fleetform::kPi;
  EXPECT_NEAR(fleetform::wrap_angle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(fleetform::wrap_angle(-kPi), kPi, 1e-12);
  EXPECT_NEAR(fleetform::wrap_angle(0.5 + 4 * kPi), 0.5, 1e-12);
  EXPECT_NEAR(fleetform::wrap_angle(-0.5 - 2 * kPi), -0.5, 1e-12);
}

TEST(Rng, NormalHasUnitMomentsAndIsReproducible) {
  fleetform::Rng a(7), b(7);
  double sum = 0, sum2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = a.normal();
    EXPECT_EQ(x, b.normal());
    sum += x;
    sum2 += x * x;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.01);
  EXPECT_NE(fleetform::Rng::derive_seed(1, 0), fleetform::Rng::derive_seed(1, 1));
}
