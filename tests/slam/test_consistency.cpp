// Monte Carlo consistency of the EKF-SLAM (docs/design.md §5.6): average pose NEES inside the
// two-sided 95 % chi-square band, errors within 3 sigma, and the map built with unknown ids.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fleetform/slam/chi2.hpp"
#include "slam/lap_fixture.hpp"

namespace fleetform::slam {
namespace {

using testing::LapResult;
using testing::LapSetup;

TEST(SlamConsistency, KnownAssociationNeesInsideChiSquareBand) {
  const int runs = 30;  // kept at 30 under the sanitizer too: the band needs the runs, not the time
  LapSetup setup = testing::default_lap(7, 30, 1.5);
  ASSERT_EQ(setup.landmarks.size(), 30u);
  if (testing::sanitizer_build()) setup.duration_s *= 0.5;  // half a lap
  std::vector<double> mean_nees;                            // per scan, averaged over runs
  double sq_pos = 0.0, sq_head = 0.0, lm_sq = 0.0;
  long samples = 0, components = 0, outside = 0, lm_entries = 0;
  for (int run = 0; run < runs; ++run) {
    const LapResult r = testing::run_lap(setup, 1000 + run);
    if (mean_nees.empty()) mean_nees.assign(r.nees.size(), 0.0);
    ASSERT_EQ(r.nees.size(), mean_nees.size());
    for (std::size_t k = 0; k < r.nees.size(); ++k) {
      ASSERT_TRUE(std::isfinite(r.nees[k])) << "run " << run << " scan " << k;
      mean_nees[k] += r.nees[k] / runs;
      sq_pos += r.sq_pos_err[k];
      sq_head += r.sq_head_err[k];
      ++samples;
    }
    components += r.components;
    outside += r.outside_3sigma;
    lm_sq += r.landmark_sq_err_sum;
    lm_entries += r.map_entries;
    EXPECT_EQ(r.duplicates, 0);
    EXPECT_EQ(r.landmarks_mapped, r.landmarks_observed);
  }
  // Compared quantity: the NEES averaged over the runs at each scan, then over the scans. Each
  // per-scan average is N eps ~ chi2(3N) for a consistent filter; the scans are strongly
  // correlated in time, so the time average is judged with the same per-scan band (as in
  // docs/design.md §5.6), and we also require most scans to lie inside that band.
  const NeesBand band = average_nees_band(3, runs);
  double time_avg = 0.0;
  int inside = 0;
  for (double e : mean_nees) {
    time_avg += e / static_cast<double>(mean_nees.size());
    if (e >= band.lower && e <= band.upper) ++inside;
  }
  const double inside_fraction = inside / static_cast<double>(mean_nees.size());
  const double pos_rmse = std::sqrt(sq_pos / samples);
  const double head_rmse = std::sqrt(sq_head / samples);
  const double outside_fraction = static_cast<double>(outside) / components;
  std::printf(
      "known: runs %d, scans %zu, mean pose NEES %.3f, band [%.3f, %.3f], scans inside %.1f %%, "
      "pose RMSE %.4f m, heading RMSE %.5f rad, landmark RMSE %.4f m, outside 3 sigma %.3f %%\n",
      runs, mean_nees.size(), time_avg, band.lower, band.upper, 100.0 * inside_fraction, pos_rmse,
      head_rmse, std::sqrt(lm_sq / lm_entries), 100.0 * outside_fraction);
  EXPECT_GT(time_avg, band.lower);
  EXPECT_LT(time_avg, band.upper);
  EXPECT_GT(inside_fraction, 0.80);
  // Gaussian: 0.27 % per component. Measured 0.9 %, almost all from one of the 30 runs whose
  // heading error sits near 2.5 sigma for most of the lap (the known mild EKF-SLAM overconfidence).
  EXPECT_LT(outside_fraction, 0.015);
  EXPECT_LT(pos_rmse, 0.10);
}

TEST(SlamConsistency, NearestAssociationMapsWellSeparatedLandmarksWithoutDuplicates) {
  LapSetup setup = testing::default_lap(11, 25, 2.5);
  ASSERT_EQ(setup.landmarks.size(), 25u);
  setup.config.association = DataAssociation::nearest;
  const int runs = testing::sanitizer_build() ? 3 : 10;
  int observed = 0, mapped = 0, duplicates = 0, wrong = 0;
  long components = 0, outside = 0;
  for (int run = 0; run < runs; ++run) {
    const LapResult r = testing::run_lap(setup, 2000 + run);
    observed += r.landmarks_observed;
    mapped += r.landmarks_mapped;
    duplicates += r.duplicates;
    wrong += r.wrong_associations;
    components += r.components;
    outside += r.outside_3sigma;
  }
  std::printf(
      "nearest: runs %d, mapped %d of %d observed, duplicates %d, misplaced %d, outside 3 "
      "sigma %.3f %%\n",
      runs, mapped, observed, duplicates, wrong, 100.0 * outside / components);
  EXPECT_GE(mapped, 0.95 * observed);
  EXPECT_EQ(duplicates, 0);
  EXPECT_EQ(wrong, 0);
  EXPECT_LT(static_cast<double>(outside) / components, 0.01);
}

}  // namespace
}  // namespace fleetform::slam
