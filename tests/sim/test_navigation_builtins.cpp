// The built-in navigation scenarios (maze, forest-goal, slam-nav) over ten seeds each: every goal
// reached, status finished, no robot touching an obstacle or another robot, and the learned map
// at least as good as the floor docs/navigation.md states (measured values there). Two seeds run
// at a time: each run is independent and deterministic, so the order does not matter.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <string>
#include <thread>
#include <vector>

#include "fleetform/scenario/scenario.hpp"
#include "fleetform/sim/simulation.hpp"

namespace fs = fleetform::scenario;
namespace fsim = fleetform::sim;

namespace {

constexpr int kSeeds = 10;

struct Outcome {
  fsim::Status status = fsim::Status::finished;
  std::string reason;
  fsim::Metrics metrics;
};

/// Runs the built-in `name` with seeds 1..kSeeds, two at a time.
std::vector<Outcome> run_seeds(const std::string& name) {
  const fs::BuiltinScenario* b = fs::find_builtin(name);
  if (b == nullptr) throw std::runtime_error("no built-in " + name);
  const fs::Scenario base = fs::parse_scenario(b->yaml, name);
  std::vector<Outcome> out(kSeeds);
  auto worker = [&](int first) {
    for (int k = first; k < kSeeds; k += 2) {
      fs::Scenario sc = base;
      sc.seed = static_cast<std::uint64_t>(k + 1);
      fsim::Simulation sim(sc);
      sim.run();
      out[k] = {sim.status(), sim.stop_reason(), sim.metrics()};
    }
  };
  std::thread other(worker, 1);
  worker(0);
  other.join();
  return out;
}

void expect_safe_and_done(const std::string& name, double iou_floor, int min_replans) {
  const std::vector<Outcome> runs = run_seeds(name);
  double least_iou = 1.0;
  for (int k = 0; k < kSeeds; ++k) {
    const Outcome& o = runs[k];
    SCOPED_TRACE(name + " seed " + std::to_string(k + 1));
    EXPECT_EQ(o.status, fsim::Status::finished) << o.reason;
    ASSERT_TRUE(o.metrics.navigation);
    const fsim::NavigationMetrics& nav = *o.metrics.navigation;
    EXPECT_EQ(nav.goals_reached, nav.goals);
    EXPECT_GE(nav.replans, min_replans);
    EXPECT_GT(nav.min_clearance_m, 0.0);
    EXPECT_EQ(o.metrics.safety.obstacle_collisions, 0);
    ASSERT_TRUE(o.metrics.formation);
    EXPECT_EQ(o.metrics.formation->collisions, 0);
    EXPECT_GE(nav.map_iou, iou_floor);
    least_iou = std::min(least_iou, nav.map_iou);
  }
  ::testing::Test::RecordProperty("least_map_iou", std::to_string(least_iou));
}

}  // namespace

TEST(NavigationBuiltins, MazeIsLeftByReplanningOnEverySeed) {
  expect_safe_and_done("maze", 0.20, 1);  // the dead end is only seen from inside it
}

TEST(NavigationBuiltins, ForestGoalIsCrossedOnEverySeed) {
  expect_safe_and_done("forest-goal", 0.10, 0);
}

TEST(NavigationBuiltins, SlamNavReachesEveryGoalOnEverySeed) {
  expect_safe_and_done("slam-nav", 0.08, 0);
}
