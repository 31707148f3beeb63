// The dynamic window: the exact arc distance against sampling, no collision on random scans,
// reaching goals in free space and turning away from a wall in closed loop.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "fleetform/common/rng.hpp"
#include "fleetform/nav/dwa.hpp"
#include "fleetform/world/lidar.hpp"

namespace fleetform::nav {
namespace {

// The first time the arc comes within `radius` of p, by sampling it finely over `duration`.
double sampled_contact(double v, double omega, double duration, const Vec2& p, double radius,
                       int n = 20000) {
  for (int k = 0; k <= n; ++k) {
    const double t = duration * k / n;
    if ((p - arc_pose(v, omega, t).head<2>()).norm() < radius) return t;
  }
  return std::numeric_limits<double>::infinity();
}

TEST(Dwa, FirstContactIsExact) {
  Rng rng(7);
  int contacts = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const double v = rng.uniform(0.05, 1.0);
    const double omega = trial % 10 == 0 ? 0.0 : rng.uniform(-3.0, 3.0);
    // Points near the arc (or near its continuation), so that most are touched.
    const Vec2 p = arc_pose(v, omega, rng.uniform(0.0, 5.0)).head<2>() +
                   Vec2(rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6));
    const double radius = rng.uniform(0.05, 0.5);
    const double exact = first_contact_s(v, omega, p, radius);
    // Over 4 s in steps of 0.2 ms.
    const double sampled = sampled_contact(v, omega, 4.0, p, radius);
    if (std::isinf(sampled)) {
      EXPECT_GT(exact, 4.0 - 1e-3) << trial;
    } else {
      ++contacts;
      EXPECT_LE(exact, sampled + 1e-9) << trial;
      EXPECT_NEAR(exact, sampled, 2.5e-4) << trial;
    }
  }
  EXPECT_GT(contacts, 60);
  EXPECT_EQ(first_contact_s(1.0, 0.0, Vec2(0.1, 0.0), 0.2), 0.0);  // starts within
  EXPECT_DOUBLE_EQ(first_contact_s(1.0, 0.0, Vec2(2.0, 0.0), 0.5), 1.5);
  EXPECT_TRUE(std::isinf(first_contact_s(1.0, 0.0, Vec2(-2.0, 0.0), 0.5)));  // behind
  EXPECT_DOUBLE_EQ(arc_pose(1.0, 0.0, 2.0).x(), 2.0);
  const Vec3 half_turn = arc_pose(1.0, 1.0, kPi);  // radius 1 left: (0, 2) facing -x
  EXPECT_NEAR(half_turn.x(), 0.0, 1e-12);
  EXPECT_NEAR(half_turn.y(), 2.0, 1e-12);
  EXPECT_NEAR(half_turn.z(), kPi, 1e-12);
}

struct Scan {
  std::vector<double> angles, ranges;
};

// A scan of random clutter: each beam hits at a random range or reads max range.
Scan random_scan(Rng& rng, int beams, double max_range) {
  Scan s;
  for (int k = 0; k < beams; ++k) {
    s.angles.push_back(-kPi + 2.0 * kPi * k / beams);
    s.ranges.push_back(rng.uniform() < 0.3 ? rng.uniform(0.3, max_range) : max_range);
  }
  return s;
}

// The pose after the command (v, omega) for dt and then braking linearly to rest over t_brake
// (both velocities together, so along the same arc), at time t.
Vec2 braking_pose(const DwaConfig& c, double v, double omega, double t) {
  const double brake = std::max(v / c.accel_max_mps2, std::abs(omega) / c.alpha_max_radps2);
  double s = std::min(t, c.dt_s);  // time at full speed equivalent
  if (t > c.dt_s) {
    const double u = std::min(t - c.dt_s, brake);
    s += brake > 0.0 ? u - 0.5 * u * u / brake : 0.0;
  }
  return arc_pose(v, omega, s).head<2>();
}

TEST(Dwa, TheChosenMotionNeverCollidesOnRandomScans) {
  Rng rng(19);
  const DwaConfig c;
  const DwaPlanner planner(c);
  const double safety = c.body_radius_m + c.margin_m;
  int moving = 0, blocked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Scan s = random_scan(rng, trial % 2 ? 64 : 181, 4.0);
    const double v = rng.uniform(0.0, c.v_max_mps), omega = rng.uniform(-1.0, 1.0);
    const Vec2 goal(rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0));
    const DwaCommand cmd = planner.choose(v, omega, goal, s.angles, s.ranges, 4.0);
    if (cmd.blocked) {
      EXPECT_EQ(cmd.v_mps, 0.0);
      ++blocked;
      continue;
    }
    moving += cmd.v_mps > 0.0;  // (a turn in place may still score best)
    EXPECT_LE(std::abs(cmd.v_mps - v), c.accel_max_mps2 * c.dt_s + 1e-12);
    EXPECT_LE(std::abs(cmd.omega_radps - omega), c.alpha_max_radps2 * c.dt_s + 1e-12);
    // Simulate the command and the stop every millisecond against every point.
    for (double t = 0.0; t <= c.dt_s + 1.0; t += 1e-3) {  // at rest by dt + 0.5 s
      const Vec2 at = braking_pose(c, cmd.v_mps, cmd.omega_radps, t);
      for (std::size_t k = 0; k < s.ranges.size(); ++k) {
        if (s.ranges[k] >= 4.0) continue;
        const Vec2 p = s.ranges[k] * Vec2(std::cos(s.angles[k]), std::sin(s.angles[k]));
        ASSERT_GE((p - at).norm(), safety - 1e-9) << trial << " t " << t;
      }
    }
  }
  EXPECT_GT(moving, 150);
  EXPECT_GT(blocked, 0);  // random points right ahead of the robot happen
}

TEST(Dwa, StopsAndTurnsInPlaceWhenEverythingCollides) {
  const DwaConfig c;
  const DwaPlanner planner(c);
  const double angles[1] = {0.0}, ranges[1] = {0.1};  // a point right ahead, inside the footprint
  // Slow: the window holds v = 0, the best turn in place is towards the goal (left).
  DwaCommand cmd = planner.choose(0.05, 0.0, Vec2(0.0, 3.0), angles, ranges, 4.0);
  EXPECT_TRUE(cmd.blocked);
  EXPECT_EQ(cmd.v_mps, 0.0);
  EXPECT_DOUBLE_EQ(cmd.omega_radps, c.alpha_max_radps2 * c.dt_s);
  // Fast: v = 0 is out of the window; an emergency stop, turning towards the goal (right).
  cmd = planner.choose(0.5, 0.0, Vec2(0.0, -3.0), angles, ranges, 4.0);
  EXPECT_TRUE(cmd.blocked);
  EXPECT_EQ(cmd.v_mps, 0.0);
  EXPECT_DOUBLE_EQ(cmd.omega_radps, -c.alpha_max_radps2 * c.dt_s);
  // The same point behind the robot does not stop it: it may move away.
  const double behind[1] = {kPi};
  cmd = planner.choose(0.5, 0.0, Vec2(3.0, 0.0), behind, ranges, 4.0);
  EXPECT_FALSE(cmd.blocked);
  EXPECT_GT(cmd.v_mps, 0.0);
}

// Runs the DWA in closed loop; returns whether the goal (world frame) was reached within 0.1 m.
// `scan` fills the ranges for a pose; `min_clearance` gets the least distance to obstacles seen.
template <class ScanFn, class Clearance>
bool drive(const DwaConfig& c, Vec3 pose, const Vec2& goal, double seconds, ScanFn&& scan,
           Clearance&& clearance, const std::vector<double>& angles, double max_range,
           double* turned = nullptr) {
  std::vector<double> ranges(angles.size());
  const DwaPlanner planner(c);
  double v = 0.0, omega = 0.0;
  for (double t = 0.0; t < seconds; t += c.dt_s) {
    const Vec2 d = goal - pose.head<2>();
    if (d.norm() < 0.1) return true;
    const double cs = std::cos(pose.z()), sn = std::sin(pose.z());
    const Vec2 goal_robot(cs * d.x() + sn * d.y(), -sn * d.x() + cs * d.y());
    scan(pose, ranges);
    const DwaCommand cmd = planner.choose(v, omega, goal_robot, angles, ranges, max_range);
    v = cmd.v_mps;
    omega = cmd.omega_radps;
    const Vec3 step = arc_pose(v, omega, c.dt_s);
    pose.head<2>() += Vec2(cs * step.x() - sn * step.y(), sn * step.x() + cs * step.y());
    pose.z() = wrap_angle(pose.z() + step.z());
    clearance(pose);
    if (turned) *turned = std::max(*turned, std::abs(pose.z()));
  }
  return false;
}

TEST(Dwa, ReachesGoalsInFreeSpace) {
  const DwaConfig c;
  std::vector<double> angles(64);
  for (int k = 0; k < 64; ++k) angles[k] = -kPi + 2.0 * kPi * k / 64;
  auto nothing = [](const Vec3&, std::vector<double>& r) { std::fill(r.begin(), r.end(), 8.0); };
  for (const Vec2& goal : {Vec2(3.0, 2.0), Vec2(-2.0, 0.0), Vec2(0.5, -1.5), Vec2(6.0, 0.0)}) {
    EXPECT_TRUE(drive(
        c, Vec3(0.0, 0.0, 0.0), goal, 40.0, nothing, [](const Vec3&) {}, angles, 8.0))
        << goal.transpose();
  }
}

TEST(Dwa, TurnsAwayFromAWallAheadWithoutTouchingIt) {
  // A wall across the way 1.5 m ahead, 4 m long, the goal behind it beyond its left end: the
  // straight line to the goal crosses the wall at y = 1.1 m.
  world::WorldConfig wc;
  world::ObstacleConfig wall;
  wall.kind = world::ObstacleKind::wall;
  wall.points = {Vec2(1.5, -2.0), Vec2(1.5, 2.0)};
  wall.thickness_m = 0.1;
  wc.obstacles.push_back(wall);
  const world::World w(wc);
  world::LidarConfig lidar;
  lidar.range_noise_m = 0.0;
  lidar.range_m = 4.0;
  std::vector<double> angles(lidar.beams);
  for (int k = 0; k < lidar.beams; ++k) angles[k] = world::beam_angle_rad(lidar, k);
  const world::BodyIndex no_bodies;
  Rng rng(1);
  auto scan = [&](const Vec3& pose, std::vector<double>& r) {
    world::scan(w, no_bodies, pose, -1, lidar, rng, r);
  };
  const DwaConfig c;
  double least = 1e9, turned = 0.0;
  auto clearance = [&](const Vec3& pose) {
    least = std::min(least, w.signed_distance(pose.head<2>()));
  };
  const bool reached =
      drive(c, Vec3(0.0, 0.1, 0.0), Vec2(3.5, 2.5), 60.0, scan, clearance, angles, 4.0, &turned);
  EXPECT_GE(least, c.body_radius_m + c.margin_m - 1e-9);  // never within the safety radius
  EXPECT_GT(turned, 0.5);                                 // it turned away (> 30 degrees)
  EXPECT_TRUE(reached);                                   // and found its way round the wall's end
}

TEST(Dwa, ValidatesItsConfigAndInputs) {
  DwaConfig c;
  EXPECT_TRUE(validate(c).empty());
  c.v_samples = 0;
  c.horizon_s = 0.01;
  c.margin_m = -1.0;
  const ConfigErrors e = validate(c);
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0].key, "horizon");
  EXPECT_EQ(e[1].key, "v_samples");
  EXPECT_EQ(e[2].key, "margin");
  EXPECT_THROW(DwaPlanner{c}, std::invalid_argument);
  const DwaPlanner planner{DwaConfig{}};
  const double a[1] = {0.0}, r[1] = {1.0}, r2[2] = {1.0, 1.0};
  EXPECT_THROW(planner.choose(0, 0, Vec2(1, 0), a, r2, 4.0), std::invalid_argument);
  EXPECT_THROW(planner.choose(std::nan(""), 0, Vec2(1, 0), a, r, 4.0), std::invalid_argument);
  EXPECT_THROW(planner.choose(0, 0, Vec2(1, 0), a, r, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace fleetform::nav
