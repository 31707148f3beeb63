// Statistics of studies against hand-computed and tabulated values.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fleetform/study/statistics.hpp"

namespace st = fleetform::study;

namespace {

TEST(StudentT, QuantilesMatchTables) {
  // Two-sided 95 % critical values (any statistics table).
  EXPECT_NEAR(st::student_t_quantile(0.975, 1), 12.7062047, 1e-6);
  EXPECT_NEAR(st::student_t_quantile(0.975, 2), 4.30265273, 1e-7);
  EXPECT_NEAR(st::student_t_quantile(0.975, 4), 2.77644511, 1e-7);
  EXPECT_NEAR(st::student_t_quantile(0.975, 9), 2.26215716, 1e-7);
  EXPECT_NEAR(st::student_t_quantile(0.975, 19), 2.09302405, 1e-7);
  EXPECT_NEAR(st::student_t_quantile(0.975, 1000), 1.96233908, 1e-7);
  EXPECT_NEAR(st::student_t_quantile(0.95, 5), 2.01504837, 1e-7);
  // Symmetry and the median.
  EXPECT_NEAR(st::student_t_quantile(0.025, 4), -2.77644511, 1e-7);
  EXPECT_EQ(st::student_t_quantile(0.5, 3), 0.0);
  // dof = 1 is Cauchy: the quantile is tan(pi (q - 1/2)).
  EXPECT_NEAR(st::student_t_quantile(0.9, 1), std::tan(M_PI * 0.4), 1e-8);
  EXPECT_TRUE(std::isnan(st::student_t_quantile(1.0, 3)));
  EXPECT_TRUE(std::isnan(st::student_t_quantile(0.5, 0)));
}

TEST(RegularizedBeta, KnownValues) {
  EXPECT_NEAR(st::regularized_beta(0.5, 2, 2), 0.5, 1e-14);        // symmetric
  EXPECT_NEAR(st::regularized_beta(0.3, 1, 1), 0.3, 1e-14);        // uniform
  EXPECT_NEAR(st::regularized_beta(0.2, 2, 1), 0.04, 1e-14);       // x^2
  EXPECT_NEAR(st::regularized_beta(0.2, 1, 3), 1 - 0.512, 1e-14);  // 1 - (1 - x)^3
  EXPECT_TRUE(std::isnan(st::regularized_beta(1.5, 1, 1)));
}

TEST(Summarize, HandComputedCase) {
  // 2, 4, 4, 4, 5, 5, 7, 9: mean 5, sum of squares 32, sample variance 32 / 7.
  const std::vector<double> v = {2, 4, 4, 4, 5, 5, 7, 9};
  const st::Summary s = st::summarize(v);
  EXPECT_EQ(s.n, 8);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_NEAR(s.std, std::sqrt(32.0 / 7.0), 1e-14);
  const double half = 2.36462425 * std::sqrt(32.0 / 7.0) / std::sqrt(8.0);  // t(0.975, 7)
  EXPECT_NEAR(s.ci95_low, 5.0 - half, 1e-7);
  EXPECT_NEAR(s.ci95_high, 5.0 + half, 1e-7);
  EXPECT_EQ(s.min, 2.0);
  EXPECT_EQ(s.max, 9.0);
}

TEST(Summarize, SkipsNonFiniteAndHandlesSmallSamples) {
  const std::vector<double> v = {NAN, 3.0, INFINITY};
  const st::Summary one = st::summarize(v);
  EXPECT_EQ(one.n, 1);
  EXPECT_EQ(one.mean, 3.0);
  EXPECT_TRUE(std::isnan(one.std));
  EXPECT_TRUE(std::isnan(one.ci95_low));
  const st::Summary none = st::summarize(std::vector<double>{NAN});
  EXPECT_EQ(none.n, 0);
  EXPECT_TRUE(std::isnan(none.mean));
  // Large offsets: the two-pass variance does not cancel.
  const st::Summary far = st::summarize(std::vector<double>{1e9 + 1, 1e9 + 2, 1e9 + 3});
  EXPECT_NEAR(far.std, 1.0, 1e-9);
}

}  // namespace
