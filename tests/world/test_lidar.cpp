// The lidar's conventions, the moving bodies, noise and determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>
#include <vector>

#include "fleetform/world/lidar.hpp"
#include "world_test_helpers.hpp"

namespace fleetform::world {
namespace {

LidarConfig noiseless(int beams, double fov_deg, double range) {
  LidarConfig c;
  c.beams = beams;
  c.fov_deg = fov_deg;
  c.range_m = range;
  c.range_noise_m = 0.0;
  return c;
}

TEST(Lidar, BeamAnglesStartAtMinusHalfTheFovCounterClockwise) {
  const LidarConfig c = noiseless(4, 360.0, 5.0);
  EXPECT_DOUBLE_EQ(beam_angle_rad(c, 0), -kPi);
  EXPECT_DOUBLE_EQ(beam_angle_rad(c, 1), -kPi / 2);
  EXPECT_DOUBLE_EQ(beam_angle_rad(c, 2), 0.0);
  EXPECT_DOUBLE_EQ(beam_angle_rad(c, 3), kPi / 2);
  EXPECT_DOUBLE_EQ(beam_angle_rad(noiseless(3, 90.0, 5.0), 1), -kPi / 4 + kPi / 6);
}

TEST(Lidar, ReadsTheWallsRelativeToTheHeadingAndRangeWhenNothingIsHit) {
  WorldConfig c;
  c.obstacles.push_back(testing::make_wall({{3, -10}, {3, 10}}, 0.2));  // face at x = 2.9
  const World world(c);
  BodyIndex bodies;
  Rng rng(1);
  std::vector<double> ranges(4);
  // Heading +y: beam 2 (angle 0) looks along +y (nothing), beam 1 (-90 deg) along +x.
  scan(world, bodies, Vec3(1.0, 0.0, kPi / 2), -1, noiseless(4, 360.0, 5.0), rng, ranges);
  EXPECT_DOUBLE_EQ(ranges[0], 5.0);
  EXPECT_NEAR(ranges[1], 1.9, 1e-12);
  EXPECT_DOUBLE_EQ(ranges[2], 5.0);
  EXPECT_DOUBLE_EQ(ranges[3], 5.0);
}

TEST(Lidar, SeesOtherBodiesButNotItsOwn) {
  const World world;
  BodyIndex bodies(1.2);
  const std::vector<Vec2> centres = {{0, 0}, {4, 0}, {0, -3}, {-20, 0}};
  const std::vector<double> radii = {0.5, 0.5, 0.25, 0.5};
  bodies.build(centres, radii);
  Rng rng(1);
  std::vector<double> ranges(4);
  scan(world, bodies, Vec3(0, 0, 0), 0, noiseless(4, 360.0, 8.0), rng, ranges);
  EXPECT_DOUBLE_EQ(ranges[2], 3.5);   // body 1 ahead
  EXPECT_DOUBLE_EQ(ranges[1], 2.75);  // body 2 to the right (-90 deg)
  EXPECT_DOUBLE_EQ(ranges[0], 8.0);   // body 3 at 19.5 m, beyond the range
  EXPECT_DOUBLE_EQ(ranges[3], 8.0);
  // Without excluding itself the robot reads 0 everywhere (it starts inside its body).
  scan(world, bodies, Vec3(0, 0, 0), -1, noiseless(4, 360.0, 8.0), rng, ranges);
  for (double r : ranges) EXPECT_EQ(r, 0.0);
}

TEST(Lidar, BodyRaycastMatchesBruteForce) {
  Rng rng(3);
  std::vector<Vec2> centres;
  std::vector<double> radii;
  for (int i = 0; i < 300; ++i) {
    centres.emplace_back(rng.uniform(-20, 20), rng.uniform(-20, 20));
    radii.push_back(rng.uniform(0.2, 0.6));
  }
  BodyIndex bodies(1.3);
  bodies.reserve(centres.size());
  bodies.build(centres, radii);
  for (int k = 0; k < 500; ++k) {
    const int own = static_cast<int>(rng.uniform() * 300);
    const double a = rng.uniform(-kPi, kPi);
    const Vec2 d(std::cos(a), std::sin(a));
    double brute = kNoHit;
    for (int i = 0; i < 300; ++i) {
      if (i != own) brute = std::min(brute, ray_disc(centres[own], d, centres[i], radii[i]));
    }
    if (brute > 10.0) brute = kNoHit;
    EXPECT_EQ(bodies.raycast(centres[own], d, 10.0, own), brute) << k;
  }
}

TEST(RayFan, WorldAndBodyFansEqualOneRaycastPerBeam) {
  Rng rng(21);
  WorldConfig c = testing::random_world(rng, 150, 40.0);
  c.bounds = Bounds{Vec2(-2, -2), Vec2(42, 42)};
  OccupancyGrid g;
  g.width = g.height = 40;
  g.resolution_m = 0.25;
  g.origin = Vec3(30.0, -1.0, 0.3);
  g.cells.resize(1600);
  for (auto& cell : g.cells) cell = rng.uniform() < 0.03 ? kCellOccupied : kCellFree;
  const World world(c, GridMap(g));
  std::vector<Vec2> centres;
  std::vector<double> radii;
  for (int i = 0; i < 200; ++i) {
    centres.emplace_back(rng.uniform(-2, 42), rng.uniform(-2, 42));
    radii.push_back(rng.uniform(0.2, 0.6));
  }
  BodyIndex bodies(1.3);
  bodies.build(centres, radii);
  FanScratch scratch;
  for (int trial = 0; trial < 200; ++trial) {
    RayFan fan;
    fan.origin = trial % 2 == 0 ? centres[trial] : Vec2(rng.uniform(-2, 42), rng.uniform(-2, 42));
    fan.beams = 1 + static_cast<int>(rng.uniform() * 400);
    const double fov = trial % 3 == 0 ? 2.0 * kPi : rng.uniform(0.1, 2.0 * kPi);
    fan.first_angle_rad = rng.uniform(-10.0, 10.0);
    fan.increment_rad = fov / fan.beams;
    fan.max_range_m = rng.uniform(0.5, 15.0);
    prepare_directions(fan, scratch);
    const std::vector<Vec2> directions = scratch.directions;
    std::vector<double> out(fan.beams);
    world.raycast_fan(fan, directions, scratch, out);
    const int own = trial % 2 == 0 ? trial : -1;
    std::vector<double> with_bodies = out;
    bodies.raycast_fan(fan, directions, own, scratch, with_bodies);
    for (int k = 0; k < fan.beams; ++k) {
      const double single = world.raycast(fan.origin, directions[k], fan.max_range_m);
      ASSERT_EQ(out[k], single) << "trial " << trial << " beam " << k;
      const double body = bodies.raycast(fan.origin, directions[k], fan.max_range_m, own);
      ASSERT_EQ(with_bodies[k], std::min(single, body)) << "trial " << trial << " beam " << k;
    }
  }
}

TEST(RayFan, ArcsSelectExactlyTheBeamsInside) {
  RayFan fan;
  fan.beams = 8;
  fan.first_angle_rad = -kPi;
  fan.increment_rad = kPi / 4;
  std::vector<int> seen;
  for_each_beam_in_arc(fan, 3.0, 0.5, [&](int k) { seen.push_back(k); });  // wraps past pi
  EXPECT_EQ(seen, (std::vector<int>{0}));
  seen.clear();
  for_each_beam_in_arc(fan, -kPi / 2, kPi / 2,
                       [&](int k) { seen.push_back(k); });  // edges included
  EXPECT_EQ(seen, (std::vector<int>{2, 3, 4}));
  seen.clear();
  for_each_beam_in_arc(fan, 0.1, 0.5, [&](int k) { seen.push_back(k); });
  EXPECT_TRUE(seen.empty());
  seen.clear();
  for_each_beam_in_arc(fan, 100.0, 7.0, [&](int k) { seen.push_back(k); });
  EXPECT_EQ(seen.size(), 8u);
}

TEST(Lidar, NoiseIsSeededGaussianAndClamped) {
  WorldConfig c;
  c.obstacles.push_back(testing::make_disc(Vec2(0, 0), 10.0));  // the robot sits inside: reads 0
  const World inside(c);
  const World empty;
  BodyIndex bodies;
  LidarConfig cfg = noiseless(2000, 360.0, 5.0);
  cfg.range_noise_m = 0.1;
  std::vector<double> a(2000), b(2000);
  Rng r1(42), r2(42);
  scan(inside, bodies, Vec3(0, 0, 0), -1, cfg, r1, a);
  scan(inside, bodies, Vec3(0, 0, 0), -1, cfg, r2, b);
  EXPECT_EQ(a, b);  // same seed, same bits
  int zeros = 0;
  for (double r : a) {
    EXPECT_GE(r, 0.0);
    zeros += r == 0.0;
  }
  EXPECT_GT(zeros, 800);  // about half the draws are negative and clamped to 0
  EXPECT_LT(zeros, 1200);
  // A hit at 3 m: mean 3, standard deviation 0.1.
  WorldConfig ring;
  ring.bounds = Bounds{Vec2(-3, -3), Vec2(3, 3)};
  const World box(ring);
  LidarConfig one = noiseless(1, 1.0, 5.0);
  one.range_noise_m = 0.1;
  double sum = 0.0, sum2 = 0.0;
  std::vector<double> r(1);
  Rng rng(7);
  for (int i = 0; i < 4000; ++i) {
    scan(box, bodies, Vec3(0, 0, 0), -1, one, rng, r);
    sum += r[0];
    sum2 += r[0] * r[0];
  }
  const double mean = sum / 4000, sd = std::sqrt(sum2 / 4000 - mean * mean);
  EXPECT_NEAR(mean, 3.0, 0.01);
  EXPECT_NEAR(sd, 0.1, 0.01);
  // No hit: exactly the range, never noisy.
  scan(empty, bodies, Vec3(0, 0, 0), -1, cfg, r1, a);
  for (double v : a) EXPECT_EQ(v, 5.0);
}

TEST(Lidar, ValidationAndPreconditions) {
  LidarConfig c;
  c.beams = 0;
  c.fov_deg = 400.0;
  c.range_m = 0.0;
  c.range_noise_m = -1.0;
  c.rate_hz = 0.0;
  const ConfigErrors e = validate(c);
  ASSERT_EQ(e.size(), 5u);
  EXPECT_EQ(e[0].key, "beams");
  EXPECT_EQ(e[1].key, "fov_deg");
  EXPECT_EQ(e[2].key, "range");
  EXPECT_EQ(e[3].key, "range_noise");
  EXPECT_EQ(e[4].key, "rate");
  EXPECT_TRUE(validate(LidarConfig{}).empty());
  const World world;
  BodyIndex bodies;
  Rng rng(1);
  std::vector<double> ranges(3);
  EXPECT_THROW(scan(world, bodies, Vec3::Zero(), -1, LidarConfig{}, rng, ranges),
               std::invalid_argument);
  const std::vector<Vec2> centres(2, Vec2::Zero());
  const std::vector<double> radii(1, 0.5);
  EXPECT_THROW(bodies.build(centres, radii), std::invalid_argument);
}

// A fleet's scans on 1, 2 and 3 threads at every SIMD level (robots dealt out round-robin, a
// scratch per thread): the same bytes, as each robot draws its noise from its own stream.
TEST(Lidar, FleetScansAreTheSameBytesForAnyThreadCount) {
  Rng rng(31);
  WorldConfig c = testing::random_world(rng, 120, 40.0);
  c.bounds = Bounds{Vec2(-2, -2), Vec2(42, 42)};
  const World world(c);
  const int robots = 300;
  std::vector<Vec3> poses;
  std::vector<Vec2> centres;
  std::vector<double> radii;
  while (static_cast<int>(poses.size()) < robots) {
    const Vec2 p(rng.uniform(0, 40), rng.uniform(0, 40));
    if (world.contains(p)) continue;
    poses.emplace_back(p.x(), p.y(), rng.uniform(-20.0, 20.0));  // any heading, not wrapped
    centres.push_back(p);
    radii.push_back(0.3);
  }
  BodyIndex bodies(4.0);
  bodies.build(centres, radii);
  LidarConfig cfg = noiseless(64, 360.0, 8.0);
  cfg.range_noise_m = 0.02;
  auto scan_all = [&](int threads, SimdLevel level) {
    std::vector<double> ranges(static_cast<std::size_t>(robots) * cfg.beams);
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) {
      pool.emplace_back([&, t] {
        FanScratch scratch;
        for (int i = t; i < robots; i += threads) {
          Rng noise(Rng::derive_seed(5, static_cast<std::uint64_t>(i)));
          scan(world, bodies, poses[i], i, cfg, noise,
               std::span<double>(ranges.data() + static_cast<std::size_t>(i) * cfg.beams,
                                 static_cast<std::size_t>(cfg.beams)),
               scratch, level);
        }
      });
    }
    for (std::thread& t : pool) t.join();
    return ranges;
  };
  // ... and at every SIMD level of the fans' arcs.
  const std::vector<double> one = scan_all(1, SimdLevel::scalar);
  for (const SimdLevel level : supported_simd_levels()) {
    EXPECT_EQ(scan_all(1, level), one) << to_string(level);
    EXPECT_EQ(scan_all(2, level), one) << to_string(level);
    EXPECT_EQ(scan_all(3, level), one) << to_string(level);
  }
  int hits = 0;
  for (double r : one) hits += r < 8.0;
  EXPECT_GT(hits, robots * cfg.beams / 10);  // the scans see things
}

}  // namespace
}  // namespace fleetform::world
