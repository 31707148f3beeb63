// Whole-system formation runs: full dynamics, NN control, potential fields (docs/design.md §4).
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "fleetform/common/rng.hpp"
#include "sim_fixture.hpp"

namespace ft = fleetform::testing;
namespace fs = fleetform::scenario;
using fleetform::Vec2;
using fleetform::Vec3;

namespace {

fs::Scenario base_scenario(int followers, double duration) {
  fs::Scenario sc;
  sc.name = "formation-n" + std::to_string(followers);
  sc.duration = duration;
  sc.robot.friction = {2.0, 1.0, 0.01};
  sc.robot.disturbance = {1.0, 0.5};
  sc.control.dynamic = fleetform::control::dynamic_controller_config("nn_velocity");
  sc.formation.spacing = followers <= 3 ? 2.1 : 2.0;  // rho >= 1.2 m leaves room for the leader
  sc.output = {false, false, false};
  fs::LeaderSpec leader;
  leader.robot.name = "leader";
  leader.robot.params = sc.robot;
  leader.robot.control = sc.control;
  leader.robot.control.nominal = sc.robot;
  leader.robot.start = Vec3(0.0, 0.0, 0.0);
  sc.leader = leader;
  return sc;
}

fs::RobotSpec follower_at(const fs::Scenario& sc, double x, double y, double theta) {
  fs::RobotSpec f;
  f.name = "f" + std::to_string(sc.followers.size() + 1);  // each robot a name of its own
  f.params = sc.robot;
  f.control = sc.control;
  f.control.nominal = sc.robot;
  f.start = Vec3(x, y, theta);
  return f;
}

/// Followers packed in a tight hexagonal cluster behind the leader, bodies 1.25 m apart.
fs::Scenario clustered(int n) {
  fs::Scenario sc = base_scenario(n, 60.0);
  const double pitch = 1.25;
  int placed = 0;
  for (int row = 0; placed < n; ++row) {
    for (int col = 0; col < 3 && placed < n; ++col, ++placed) {
      sc.followers.push_back(follower_at(sc, -2.2 - row * pitch * 0.866,
                                         (col - 1) * pitch + (row % 2) * 0.5 * pitch, 0.0));
    }
  }
  return sc;
}

/// Followers at random places and headings in a 10 m x 10 m box, bodies at least 1.3 m apart
/// and clear of the leader.
fs::Scenario random_start(int n, std::uint64_t seed) {
  fs::Scenario sc = base_scenario(n, 80.0);
  fleetform::Rng rng(seed);
  std::vector<Vec2> axles{Vec2(0.0, 0.0)};
  while (static_cast<int>(sc.followers.size()) < n) {
    const Vec2 p(rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0));
    bool clear = true;
    for (const Vec2& q : axles) clear = clear && (p - q).norm() >= 1.3;
    if (!clear) continue;
    axles.push_back(p);
    sc.followers.push_back(follower_at(sc, p.x(), p.y(), rng.uniform(-3.14159, 3.14159)));
  }
  return sc;
}

void expect_formed(const fs::Scenario& sc, const std::string& label) {
  const auto result = ft::run_quiet(sc, ft::fresh_dir(label));
  ASSERT_FALSE(result.diverged) << label << ": " << result.message;
  const auto& f = result.metrics["formation"];
  EXPECT_FALSE(f["time_to_formation_s"].is_null())
      << label << " never formed: final radius error " << f["radius_error_final_max_m"]
      << ", spacing error " << f["spacing_error_final_max_m"];
  EXPECT_EQ(f["collisions"].get<int>(), 0) << label;
  EXPECT_GT(f["min_robot_distance_m"].get<double>(), 2 * sc.robot.body_radius) << label;
}

}  // namespace

TEST(FormationRuns, EveryPolygonFromAClusteredStart) {
  for (int n = 2; n <= 8; ++n) {
    fs::Scenario sc = clustered(n);
    if (n == 2) sc.formation.spacing = 2.6;  // rho = L/2 must leave room for the leader's body
    expect_formed(sc, "clustered-n" + std::to_string(n));
  }
}

TEST(FormationRuns, EveryPolygonFromRandomStarts) {
  for (int n = 2; n <= 8; ++n) {
    fs::Scenario sc = random_start(n, 100 + n);
    if (n == 2) sc.formation.spacing = 2.6;
    expect_formed(sc, "random-n" + std::to_string(n));
  }
}

TEST(FormationRuns, InvariantUnderRotationAndTranslationOfTheWholeProblem) {
  fs::Scenario sc = fs::parse_scenario(fs::find_builtin("paper-fig5a")->yaml, "paper-fig5a");
  sc.duration = 30.0;
  sc.output = {false, false, true};
  const double angle = 0.7;
  const Vec2 shift(5.0, -3.0);
  const Eigen::Rotation2Dd rot(angle);
  fs::Scenario moved = sc;
  auto move_pose = [&](Vec3& pose) {
    const Vec2 p = rot * pose.head<2>() + shift;
    pose = Vec3(p.x(), p.y(), pose.z() + angle);
  };
  move_pose(moved.leader->robot.start);
  for (Vec2& w : moved.leader->robot.path->waypoints) w = rot * w + shift;
  for (auto& f : moved.followers) move_pose(f.start);
  const auto a = ft::run_quiet(sc, ft::fresh_dir("invariance-a"));
  const auto b = ft::run_quiet(moved, ft::fresh_dir("invariance-b"));
  // Every metric is a distance: equal up to round-off.
  for (const char* key : {"radius_error_rms_m", "radius_error_final_max_m",
                          "spacing_error_final_max_m", "min_robot_distance_m"}) {
    EXPECT_NEAR(a.metrics["formation"][key].get<double>(),
                b.metrics["formation"][key].get<double>(), 1e-6)
        << key;
  }
  EXPECT_NEAR(a.metrics["tracking"]["rms_m"].get<double>(),
              b.metrics["tracking"]["rms_m"].get<double>(), 1e-6);
}

TEST(FormationRuns, VirtualPointModeAndVirtualLeaderForm) {
  fs::Scenario sc = fs::parse_scenario(fs::find_builtin("virtual-leader")->yaml, "virtual-leader");
  sc.duration = 60.0;
  sc.output = {false, false, false};
  const auto result = ft::run_quiet(sc, ft::fresh_dir("virtual-point"));
  ASSERT_FALSE(result.diverged) << result.message;
  const auto& f = result.metrics["formation"];
  EXPECT_FALSE(f["time_to_formation_s"].is_null());
  EXPECT_EQ(f["collisions"].get<int>(), 0);
  // In virtual_point mode the robots track their virtual points: that error is the tracking metric.
  EXPECT_LT(result.metrics["tracking"]["rms_second_half_m"].get<double>(), 0.01);
}

TEST(FormationRuns, FixedOrientationPutsSlotZeroAtTheRequestedAngle) {
  // A virtual leader (no body) at the centre, so that every slot is reachable whatever heading a
  // follower arrives with (behind a physical leader's body that depends on the heading).
  fs::Scenario sc = random_start(4, 104);
  sc.leader->type = fs::LeaderType::virtual_point;
  sc.formation.fixed_orientation = true;
  sc.formation.orientation = 0.5;
  sc.output = {false, false, true};
  const auto dir = ft::fresh_dir("fixed-orientation");
  const auto result = ft::run_quiet(sc, dir);
  ASSERT_FALSE(result.diverged) << result.message;
  EXPECT_FALSE(result.metrics["formation"]["time_to_formation_s"].is_null());
  // Final control points: their angles around the centre are orientation + k pi/2 (mod 2 pi).
  std::istringstream csv(ft::read_file(dir / "robots.csv"));
  std::string line, last_rows[5];
  int count = 0;
  std::getline(csv, line);
  while (std::getline(csv, line)) last_rows[count++ % 5] = line;
  double px[5], py[5];
  for (const std::string& row : last_rows) {
    std::istringstream r(row);
    std::string cell[14];
    for (auto& c : cell) std::getline(r, c, ',');
    const int id = std::stoi(cell[1]);
    px[id] = std::stod(cell[8]);
    py[id] = std::stod(cell[9]);
  }
  for (int k = 1; k <= 4; ++k) {
    const double angle = std::atan2(py[k], px[k]);  // the virtual leader holds (0, 0)
    const double offset = std::remainder(angle - 0.5, fleetform::kPi / 2.0);
    EXPECT_NEAR(offset, 0.0, 0.05) << "follower " << k;
  }
}

TEST(FormationRuns, FollowersStartingFromOnePointSeparateWithoutNaNAndForm) {
  // The paper starts its followers from one point: physically overlapping bodies. The fields'
  // tie-breaks must separate them (no NaN, no stall) and the polygon must still form.
  fs::Scenario sc = base_scenario(3, 60.0);
  sc.formation.spacing = 2.1;
  for (int k = 0; k < 3; ++k) sc.followers.push_back(follower_at(sc, -3.0, 0.0, 0.0));
  sc.output = {false, false, true};
  const auto dir = ft::fresh_dir("coincident");
  const auto result = ft::run_quiet(sc, dir);
  ASSERT_FALSE(result.diverged) << result.message;
  EXPECT_EQ(ft::read_file(dir / "robots.csv").find("nan"), std::string::npos);
  const auto& f = result.metrics["formation"];
  EXPECT_FALSE(f["time_to_formation_s"].is_null());
  // They start overlapping (counted as contacts at t = 0), then never touch again.
  EXPECT_LE(f["collisions"].get<int>(), 3);
  std::istringstream csv(ft::read_file(dir / "formation.csv"));
  std::string line;
  std::getline(csv, line);
  double last_min_distance = 0.0;
  while (std::getline(csv, line)) {
    std::istringstream row(line);
    std::string cell;
    for (int i = 0; i < 5; ++i) std::getline(row, cell, ',');
    last_min_distance = std::stod(cell);
  }
  EXPECT_GT(last_min_distance, 2 * sc.robot.body_radius);
}
