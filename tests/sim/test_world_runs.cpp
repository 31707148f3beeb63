// Runs in worlds of polygons, walls and maps: collisions and clearance over every kind of
// geometry, the lidar stage (analytic ranges, noise streams, thread counts), scans.csv, and the
// built-in world scenarios without obstacle collisions.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "fleetform/scenario/scenario.hpp"
#include "fleetform/sim/run_folder_writer.hpp"
#include "fleetform/sim/simulation.hpp"
#include "sim_fixture.hpp"

namespace fs = fleetform::scenario;
namespace fsim = fleetform::sim;
namespace ft = fleetform::testing;
using fleetform::Vec2;

namespace {

fs::Scenario builtin(const std::string& name) {
  return fs::parse_scenario(fs::find_builtin(name)->yaml, "builtin:" + name);
}

// A standalone robot driving at a wall across its path (x = 3): nothing steers it away.
const std::string kIntoTheWall =
    "name: wall\n"
    "duration: 12.0\n"
    "robots:\n"
    "  - start: [0.0, 0.0, 0.0]\n"
    "    path: {type: waypoints, waypoints: [[0.8, 0.0], [8.0, 0.0]], speed: 0.5}\n"
    "world:\n"
    "  obstacles:\n"
    "    - {wall: [[3.0, -2.0], [3.0, 2.0]], thickness: 0.2}\n";

// A leader with a lidar facing a wall at x = 2 (surface 1.9), a follower beside it.
const std::string kLidar =
    "name: lidar\n"
    "duration: 2.0\n"
    "leader:\n"
    "  start: [0.0, 0.0, 0.0]\n"
    "  path: {type: hold}\n"
    "  lidar: {beams: 8, fov_deg: 360, range: 6.0, range_noise: 0.0, rate: 10}\n"
    "followers:\n"
    "  - start: [0.0, 2.0, 0.0]\n"
    "  - start: [0.0, -2.0, 0.0]\n"
    "formation: {spacing: 3.5, sensing_range: 4.0}\n"
    "world:\n"
    "  obstacles:\n"
    "    - {wall: [[2.0, -10.0], [2.0, 10.0]], thickness: 0.2}\n";

}  // namespace

TEST(WorldRuns, CollisionsAndClearanceCountWallsToo) {
  const fs::Scenario sc = fs::parse_scenario(kIntoTheWall, "wall.yaml");
  fsim::Simulation sim(sc);
  sim.run();
  const fsim::Metrics m = sim.metrics();
  EXPECT_EQ(m.safety.obstacle_collisions, 1);
  ASSERT_TRUE(m.safety.min_obstacle_clearance_m);
  EXPECT_LT(*m.safety.min_obstacle_clearance_m, 0.0);
}

TEST(WorldRuns, LidarSeesTheWallAndTheOtherBodiesAtTheirTrueRanges) {
  const fs::Scenario sc = fs::parse_scenario(kLidar, "lidar.yaml");
  fsim::Simulation sim(sc);
  const std::span<const double> ranges = sim.scan(fsim::RobotId(0));
  const std::span<const double> angles = sim.scan_angles(0);
  ASSERT_EQ(ranges.size(), 8u);
  ASSERT_EQ(angles.size(), 8u);
  EXPECT_TRUE(sim.scan(1).empty());  // the followers carry none
  EXPECT_TRUE(sim.scan_angles(1).empty());
  EXPECT_THROW(sim.scan(3), std::invalid_argument);
  EXPECT_THROW(sim.scan(fsim::RobotId()), std::invalid_argument);
  // Beams at -180, -135, ..., 135 degrees from the heading (+x) at t = 0, from (0, 0).
  const double body = sc.followers[0].params.body_radius;
  for (std::size_t k = 0; k < 8; ++k) {
    const double a = angles[k];
    EXPECT_NEAR(a, -fleetform::kPi + k * fleetform::kPi / 4.0, 1e-12);
    double expected = 6.0;  // no hit: range_max exactly
    if (std::cos(a) > 1e-9) expected = std::min(expected, 1.9 / std::cos(a));
    if (std::abs(std::cos(a)) < 1e-9) expected = 2.0 - body;  // the follower straight above/below
    EXPECT_NEAR(ranges[k], expected, 1e-9) << k;
  }
}

TEST(WorldRuns, LidarScansGiveTheSameBytesForOneAndTwoThreads) {
  fs::Scenario sc = builtin("forest");
  sc.duration = 3.0;
  for (fs::RobotSpec& f : sc.followers) f.lidar = fleetform::world::LidarConfig{};  // 360 beams
  sc.output.scans_every = 1;
  auto folder = [&](int threads) {
    const auto dir = ft::fresh_dir("world-threads-" + std::to_string(threads));
    fsim::SimulationOptions options;
    options.threads = threads;
    options.grain = 1;
    fsim::Simulation sim(sc, options);
    fsim::RunFolderWriter writer(dir);
    sim.add_observer(writer);
    sim.run();
    return std::pair(ft::read_file(dir / "scans.csv"), ft::read_file(dir / "robots.csv"));
  };
  const auto one = folder(1), two = folder(2);
  EXPECT_GT(one.first.size(), 10000u);
  EXPECT_TRUE(one.first == two.first);
  EXPECT_TRUE(one.second == two.second);
}

TEST(WorldRuns, ScansCsvHoldsEveryKthLogTickOfEveryLidar) {
  fs::Scenario sc = fs::parse_scenario(kLidar, "lidar.yaml");
  sc.output.scans_every = 4;  // log every 0.05 s: 41 log ticks, rows at 0, 4, ..., 40
  const auto dir = ft::fresh_dir("world-scans-every");
  ft::run_quiet(sc, dir);
  const std::string text = ft::read_file(dir / "scans.csv");
  ASSERT_EQ(text.rfind("t_s,robot,beam,angle_rad,range_m\n", 0), 0u);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n') - 1, 11 * 8);
  sc.output.scans_every.reset();
  const auto none = ft::fresh_dir("world-scans-none");
  ft::run_quiet(sc, none);
  EXPECT_FALSE(std::filesystem::exists(none / "scans.csv"));
}

TEST(WorldRuns, BuiltinWorldScenariosFormWithoutAnyCollision) {
  for (const char* name : {"corridor", "office-map", "forest"}) {
    fs::Scenario sc = builtin(name);
    sc.duration = 25.0;  // the first pillars, doorways and trees (full runs: docs/results.md)
    fsim::Simulation sim(sc);
    sim.run();
    EXPECT_EQ(sim.status(), fsim::Status::finished) << name;
    const fsim::Metrics m = sim.metrics();
    EXPECT_EQ(m.safety.obstacle_collisions, 0) << name;
    ASSERT_TRUE(m.safety.min_obstacle_clearance_m) << name;
    EXPECT_GT(*m.safety.min_obstacle_clearance_m, 0.0) << name;
    // The polygon fits the free space: the formation is reached and there are no collisions.
    ASSERT_TRUE(m.formation) << name;
    EXPECT_TRUE(m.formation->time_to_formation_s) << name << ": the formation never formed";
    EXPECT_EQ(m.formation->collisions, 0) << name;
  }
}
