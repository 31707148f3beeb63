// The SLAM leader in the closed loop: the default scenario, paper-fig6.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "sim_fixture.hpp"

namespace ft = fleetform::testing;
namespace fs = fleetform::scenario;

TEST(SlamRuns, PaperFig6IsConsistentMapsEveryLandmarkOnceAndHoldsTheFormation) {
  const int seeds = ft::sanitizer_build() ? 2 : 5;
  double nees_sum = 0.0;
  for (int seed = 1; seed <= seeds; ++seed) {
    fs::Scenario sc =
        fs::parse_scenario(fs::find_builtin(fs::kDefaultScenario)->yaml, "paper-fig6");
    sc.seed = static_cast<std::uint64_t>(seed);
    sc.output = {false, false, false};
    const auto dir = ft::fresh_dir("fig6-seed" + std::to_string(seed));
    const auto result = ft::run_quiet(sc, dir);
    ASSERT_FALSE(result.diverged) << result.message;
    const auto& s = result.metrics["slam"];
    EXPECT_EQ(s["landmarks_mapped"].get<int>(), s["landmarks_true"].get<int>()) << "seed " << seed;
    EXPECT_EQ(s["map_entries"].get<int>(), s["landmarks_true"].get<int>()) << "seed " << seed;
    EXPECT_LT(s["pose_rmse_m"].get<double>(), 0.08) << "seed " << seed;
    nees_sum += s["nees_mean"].get<double>();
    const auto& f = result.metrics["formation"];
    EXPECT_FALSE(f["time_to_formation_s"].is_null()) << "seed " << seed;
    EXPECT_EQ(f["collisions"].get<int>(), 0) << "seed " << seed;

    // The leader's true error stays inside its own 3-sigma bounds (slam.csv), almost always.
    std::istringstream csv(ft::read_file(dir / "slam.csv"));
    std::string line;
    std::getline(csv, line);
    int rows = 0, outside = 0;
    while (std::getline(csv, line)) {
      double v[15];
      char comma;
      std::istringstream row(line);
      for (int i = 0; i < 15; ++i) row >> v[i] >> comma;
      const double sx = std::sqrt(v[7]), sy = std::sqrt(v[10]);
      if (!(sx > 0.0 && sy > 0.0)) continue;  // t = 0: the start pose is known exactly
      ++rows;
      outside += std::abs(v[1] - v[4]) > 3.0 * sx || std::abs(v[2] - v[5]) > 3.0 * sy;
    }
    ASSERT_GT(rows, 1000);
    EXPECT_LT(static_cast<double>(outside) / rows, 0.03) << "seed " << seed;
  }
  // Average NEES over seeds and time: near its 3 degrees of freedom (docs/design.md §5.6;
  // the Monte Carlo band test of the filter itself is in tests/slam).
  const double nees = nees_sum / seeds;
  EXPECT_GT(nees, 2.0);
  EXPECT_LT(nees, 4.5);
}
