// The label-free map evaluation: the Hungarian assignment equals brute force over all
// assignments, and the geometric match recovers an unknown rigid transform, counting duplicates,
// clutter and missing landmarks without looking at any label.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "fleetform/common/rng.hpp"
#include "fleetform/slam/map_assign.hpp"

namespace fleetform::slam {
namespace {

/// Minimum total cost over every assignment of min(r, c) pairs, by enumerating permutations.
double brute_force_cost(const Eigen::MatrixXd& cost) {
  const bool rows_first = cost.rows() <= cost.cols();
  const Eigen::MatrixXd a = rows_first ? cost : Eigen::MatrixXd(cost.transpose());
  std::vector<int> cols(static_cast<std::size_t>(a.cols()));
  std::iota(cols.begin(), cols.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    double sum = 0.0;
    for (Eigen::Index i = 0; i < a.rows(); ++i) sum += a(i, cols[static_cast<std::size_t>(i)]);
    best = std::min(best, sum);
  } while (std::next_permutation(cols.begin(), cols.end()));
  return best;
}

TEST(OptimalAssignment, EqualsBruteForceOnRandomMatrices) {
  Rng rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    const int r = 1 + static_cast<int>(rng.uniform() * 6);
    const int c = 1 + static_cast<int>(rng.uniform() * 6);
    Eigen::MatrixXd cost(r, c);
    for (int i = 0; i < r; ++i) {
      // Integer costs make ties common, which the algorithm must also get right.
      for (int j = 0; j < c; ++j) cost(i, j) = std::floor(rng.uniform(0.0, 5.0));
    }
    const std::vector<int> out = optimal_assignment(cost);
    ASSERT_EQ(out.size(), static_cast<std::size_t>(r));
    double sum = 0.0;
    std::vector<int> used(static_cast<std::size_t>(c), 0);
    int assigned = 0;
    for (int i = 0; i < r; ++i) {
      if (out[static_cast<std::size_t>(i)] < 0) continue;
      ++assigned;
      ASSERT_LT(out[static_cast<std::size_t>(i)], c);
      ASSERT_EQ(used[static_cast<std::size_t>(out[static_cast<std::size_t>(i)])]++, 0);
      sum += cost(i, out[static_cast<std::size_t>(i)]);
    }
    EXPECT_EQ(assigned, std::min(r, c));
    EXPECT_DOUBLE_EQ(sum, brute_force_cost(cost)) << "trial " << trial;
  }
  EXPECT_THROW(optimal_assignment(Eigen::MatrixXd::Constant(2, 2, NAN)), std::invalid_argument);
}

TEST(GeometricMatch, RecoversTheTransformAndCountsExtrasWithoutLabels) {
  Rng rng(9);
  std::vector<Vec2> truth;
  while (truth.size() < 12) {
    const Vec2 p(rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0));
    bool apart = true;
    for (const Vec2& q : truth) apart = apart && (p - q).norm() > 1.0;
    if (apart) truth.push_back(p);
  }
  // The map frame: truth = T(map) with T a rotation of 2 rad and a shift, so map = T^-1(truth).
  const double angle = 2.0;
  const Vec2 shift(3.0, -4.0);
  const RigidTransform2 inverse_rotation{-angle, Vec2::Zero()};
  std::vector<Vec2> entries;
  for (std::size_t k = 1; k < truth.size(); ++k) {  // landmark 0 is never mapped
    entries.push_back(inverse_rotation.apply(truth[k] - shift) +
                      Vec2(rng.normal(0.0, 0.02), rng.normal(0.0, 0.02)));
  }
  entries.push_back(entries[3] + Vec2(0.1, 0.05));  // a duplicate within the gate
  entries.push_back(entries[5] + Vec2(-0.6, 0.0));  // a misplaced copy beyond it
  entries.push_back(Vec2(40.0, 40.0));              // clutter far from everything
  std::reverse(entries.begin(), entries.end());     // order carries no information

  const GeometricMatch g = match_map_geometric(entries, truth, 0.3);
  EXPECT_EQ(g.matched, 11);
  EXPECT_EQ(g.extra_entries, 3);
  EXPECT_NEAR(wrap_angle(g.alignment.angle_rad - angle), 0.0, 0.01);
  EXPECT_NEAR((g.alignment.translation - shift).norm(), 0.0, 0.03);
  EXPECT_LT(g.rmse_m, 0.05);
  // One-to-one: no landmark is assigned twice, and the clutter (now entry 0) is unassigned.
  std::vector<int> seen(truth.size(), 0);
  for (int t : g.truth_of_entry) {
    if (t >= 0) {
      EXPECT_EQ(seen[static_cast<std::size_t>(t)]++, 0);
    }
  }
  EXPECT_EQ(g.truth_of_entry[0], -1);
  EXPECT_EQ(seen[0], 0);
}

TEST(GeometricMatch, SmallMapsAndBadGate) {
  const std::vector<Vec2> truth = {Vec2(0.0, 0.0), Vec2(2.0, 0.0)};
  const GeometricMatch one = match_map_geometric({Vec2(0.1, 0.0)}, truth, 0.3);
  EXPECT_EQ(one.matched, 1);  // the identity transform: within the gate of landmark 0
  EXPECT_EQ(one.extra_entries, 0);
  const GeometricMatch none = match_map_geometric({}, truth, 0.3);
  EXPECT_EQ(none.matched, 0);
  EXPECT_EQ(none.rmse_m, -1.0);
  EXPECT_THROW(match_map_geometric(truth, truth, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace fleetform::slam
