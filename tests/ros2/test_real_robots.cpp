// Real robots (`hardware: ros2`, docs/ros2.md "Real robots"): four played unicycles (other
// processes, plain Cyclone C API) are driven by `fleetform run --ros2` into the square around a
// virtual leader, and one that falls silent is reported lost while the others form the triangle.
// The verdict comes from the players' own final poses, not from fleetform's outputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "fleetform/common/types.hpp"
#include "fleetform/ros2/bridge.hpp"
#include "fleetform/scenario/scenario.hpp"
#include "fleetform/sim/simulation.hpp"
#include "ros2/dds_test_support.hpp"
#include "test_files.hpp"

namespace ft = fleetform::testing;
using fleetform::kPi;

namespace {

constexpr double kDuration_s = 10.0;  // simulated = wall seconds (real time)
constexpr double kSpacing_m = 2.0;
constexpr double kLookahead_m = 0.8;  // the default d: the control point the polygon places

/// Where a robot's odometry frame sits in the world (its `start`).
struct Start {
  double x, y, theta;
};
using Starts = std::vector<Start>;
const Starts kNear = {{1.0, -1.6, 0.3}, {1.8, 0.9, 1.2}, {-1.2, 1.4, 2.5}, {-1.5, -1.2, -1.9}};
// follower2 far out: it falls silent on its way in, so that its stopped body stays clear of the
// triangle the others then form (a robot stopped on the polygon's ring would hold them off it).
const Starts kOneFar = {{1.0, -1.6, 0.3}, {5.0, 3.5, -2.5}, {-1.2, 1.4, 2.5}, {-1.5, -1.2, -1.9}};

std::filesystem::path scenario_file(const std::filesystem::path& dir, const Starts& starts,
                                    int silent) {
  std::ofstream out(dir / "real.yaml");
  out << "name: real-robots\nduration: " << kDuration_s << "\n"
      << "leader: {type: virtual, start: [0, 0, 0]}\n"
      << "formation: {spacing: " << kSpacing_m << ", sensing_range: 4.0}\n"
      << "output: {plots: false, replay: false}\n"
      << "followers:\n";
  for (std::size_t k = 0; k < starts.size(); ++k) {
    // 2 s: the first odometry must come through DDS discovery in time; 1 s for the robot that
    // falls silent once it has reported.
    const Start& s = starts[k];
    out << "  - {start: [" << s.x << ", " << s.y << ", " << s.theta
        << "], hardware: ros2, hardware_timeout: " << (static_cast<int>(k) == silent ? 1.0 : 2.0)
        << "}\n";
  }
  return dir / "real.yaml";
}

struct Pose {
  double x = NAN, y = NAN, theta = NAN;
};

/// A player's control point in the world from the pose it wrote (in its own odometry frame,
/// placed at its start): start ⊕ pose, then d ahead of the axle.
fleetform::Vec2 control_point(const Start& start, const Pose& p) {
  const double c = std::cos(start.theta), s = std::sin(start.theta);
  const double x = start.x + c * p.x - s * p.y;
  const double y = start.y + s * p.x + c * p.y;
  const double theta = start.theta + p.theta;
  return {x + kLookahead_m * std::cos(theta), y + kLookahead_m * std::sin(theta)};
}

struct Outcome {
  int status = -1;
  std::string err;
  std::vector<Pose> poses;  // per player, from its file
  std::filesystem::path run;
  Starts starts;
};

/// Four players (player `silent` stops publishing at silent_at_s of its own clock), then the run.
Outcome run_with_players(const std::string& tag, int domain, const Starts& starts, int silent,
                         double silent_at_s) {
  const auto dir = ft::fresh_dir("ros2-real-" + tag);
  const std::filesystem::path file = scenario_file(dir, starts, silent);
  std::vector<std::unique_ptr<ft::Player>> players;
  for (std::size_t k = 0; k < starts.size(); ++k) {
    const double stop = static_cast<int>(k) == silent ? silent_at_s : -1.0;
    const std::string n = std::to_string(k + 1);
    // The players outlive the run; fleetform sends (0, 0) when it ends.
    players.push_back(std::make_unique<ft::Player>("robot " + std::to_string(domain) + " follower" +
                                                   n + " " + std::to_string(kDuration_s + 1.5) +
                                                   " " + std::to_string(stop) + " " +
                                                   (dir / ("pose" + n + ".txt")).string()));
  }
  Outcome o;
  o.run = dir / "run";
  o.starts = starts;
  const std::string cmd = std::string(FLEETFORM_BINARY_DIR) + "/fleetform run " + file.string() +
                          " --ros2 --ros-domain " + std::to_string(domain) +
                          " -q --no-figures -o " + o.run.string() + " >" +
                          (dir / "out.txt").string() + " 2>" + (dir / "err.txt").string();
  const int raw = std::system(cmd.c_str());
  o.status = WEXITSTATUS(raw);
  o.err = ft::read_file(dir / "err.txt");
  for (std::size_t k = 0; k < starts.size(); ++k) {
    std::vector<std::string> lines;
    EXPECT_EQ(players[k]->finish(lines), 0) << "player " << k + 1;
    Pose p;
    std::ifstream in(dir / ("pose" + std::to_string(k + 1) + ".txt"));
    in >> p.x >> p.y >> p.theta;
    o.poses.push_back(p);
  }
  return o;
}

/// The control points of the players `who` sit on the polygon of their number around the leader
/// at the origin: radius rho = L / (2 sin(pi / n)), neighbours 2 pi / n apart.
void expect_polygon(const Outcome& o, const std::vector<std::size_t>& who) {
  const auto n = static_cast<double>(who.size());
  const double rho = kSpacing_m / (2.0 * std::sin(kPi / n));
  std::vector<double> angles;
  for (std::size_t k : who) {
    const fleetform::Vec2 p = control_point(o.starts[k], o.poses[k]);
    EXPECT_NEAR(p.norm(), rho, 0.05 * rho) << "player " << k + 1 << " at " << p.transpose();
    angles.push_back(std::atan2(p.y(), p.x()));
  }
  std::sort(angles.begin(), angles.end());
  for (std::size_t i = 0; i < angles.size(); ++i) {
    const double next = i + 1 < angles.size() ? angles[i + 1] : angles[0] + 2.0 * kPi;
    EXPECT_NEAR(next - angles[i], 2.0 * kPi / n, 0.1) << "gap " << i;
  }
}

}  // namespace

TEST(Ros2RealRobots, FourPlayedRobotsAreBroughtIntoTheSquare) {
  const Outcome o = run_with_players("square", ft::test_domain(21), kNear, -1, -1.0);
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_EQ(o.err.find("lost"), std::string::npos) << o.err;
  expect_polygon(o, {0, 1, 2, 3});
  EXPECT_FALSE(std::filesystem::exists(o.run / "events.csv"));  // nothing happened to anyone
}

TEST(Ros2RealRobots, ARobotThatFallsSilentIsLostAndTheOthersReform) {
  const Outcome o = run_with_players("lost", ft::test_domain(22), kOneFar, 1, 1.5);
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_NE(o.err.find("robot 'follower2' lost at t = "), std::string::npos) << o.err;
  const std::string events = ft::read_file(o.run / "events.csv");
  EXPECT_NE(events.find(",lost,2,"), std::string::npos) << events;  // robot 2: follower2
  EXPECT_NE(ft::read_file(o.run / "metrics.json").find("\"lost\""), std::string::npos);
  expect_polygon(o, {0, 2, 3});  // the triangle of the three others
}

TEST(Ros2RealRobots, TheBridgeRefusesARealRobotOutOfRealTime) {
  fleetform::sim::Simulation sim(
      fleetform::scenario::parse_scenario("leader: {type: virtual, start: [0, 0, 0]}\n"
                                          "followers:\n  - {start: [1, 0, 0], hardware: ros2}\n",
                                          "real.yaml"));
  fleetform::ros2::BridgeOptions options;
  options.network.domain_id = ft::test_domain(23);
  options.realtime_factor = 0.0;
  fleetform::ros2::Bridge bridge(options);
  EXPECT_THROW(bridge.attach(sim), std::invalid_argument);
}

TEST(Ros2RealRobots, EveryCommandOnTheWireIsWithinTheRobotsLimit) {
  // One played robot far from its place (4 m behind, facing away): the kinematic law asks for
  // more than 0.1 m/s and 0.3 rad/s; what the player receives never exceeds them, and reaches
  // them (the limit binds).
  constexpr double kMaxSpeed = 0.1, kMaxTurnRate = 0.3;
  const int domain = ft::test_domain(25);
  const auto dir = ft::fresh_dir("ros2-real-limit");
  std::ofstream(dir / "limit.yaml")
      << "duration: 3\nleader: {type: virtual, start: [0, 0, 0]}\n"
         "formation: {spacing: 2.0, sensing_range: 4.0}\noutput: {plots: false, replay: false}\n"
         "followers:\n  - {start: [-4, 0, 3.0], hardware: ros2, hardware_timeout: 2.0, "
      << "hardware_max_speed: " << kMaxSpeed << ", hardware_max_turn_rate: " << kMaxTurnRate
      << "}\n";
  ft::Player player("robot " + std::to_string(domain) + " follower1 4.5");
  const std::string cmd = std::string(FLEETFORM_BINARY_DIR) + "/fleetform run " +
                          (dir / "limit.yaml").string() + " --ros2 --ros-domain " +
                          std::to_string(domain) + " -q --no-figures -o " + (dir / "run").string() +
                          " 2>" + (dir / "err.txt").string();
  const int raw = std::system(cmd.c_str());
  ASSERT_EQ(WEXITSTATUS(raw), 0) << ft::read_file(dir / "err.txt");
  std::vector<std::string> lines;
  ASSERT_EQ(player.finish(lines), 0);
  double max_v = -1.0, max_omega = -1.0;
  for (const std::string& line : lines) {
    if (line.rfind("max_command ", 0) == 0) {
      std::sscanf(line.c_str(), "max_command %lf %lf", &max_v, &max_omega);
    }
  }
  EXPECT_LE(max_v, kMaxSpeed + 1e-12);
  EXPECT_LE(max_omega, kMaxTurnRate + 1e-12);
  // The limit binds: some command was scaled down to it (in v or in omega).
  EXPECT_GT(std::max(max_v / kMaxSpeed, max_omega / kMaxTurnRate), 1.0 - 1e-9)
      << max_v << " " << max_omega;
}
