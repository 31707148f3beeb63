// The fans cull primitives by angle with cheap, widened arcs (fast_atan2, kArcMargin_rad) and skip
// beams already nearer than a primitive; neither may drop a primitive a beam hits. Checked
// against an exact brute force (every primitive's exact kernel on every beam, so the values must
// be equal bit for bit) on random worlds of many seeds, and on beams built to graze the very
// edges of the arcs (a disc's tangent, a segment's end, a wall's round end), where an arc that
// were not widened by more than the angles' error would cull the hit.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fleetform/common/simd.hpp"
#include "fleetform/world/bodies.hpp"
#include "fleetform/world/fast_angle.hpp"
#include "world_test_helpers.hpp"

namespace fleetform::world {
namespace {

/// The first hit along o + t d among all of the config's primitives, each by its exact kernel
/// (the World's own pieces: discs, polygon edges, wall capsules, the outer wall).
double kernel_raycast(const WorldConfig& c, const Vec2& o, const Vec2& d, double range) {
  double best = kNoHit;
  if (c.bounds) {
    for (int a = 0; a < 2; ++a) {
      if (d[a] > 0.0) best = std::min(best, (c.bounds->max[a] - o[a]) / d[a]);
      if (d[a] < 0.0) best = std::min(best, (c.bounds->min[a] - o[a]) / d[a]);
    }
  }
  for (const ObstacleConfig& ob : c.obstacles) {
    const std::vector<Vec2>& p = ob.points;
    if (ob.kind == ObstacleKind::disc) {
      best = std::min(best, ray_disc(o, d, ob.center, ob.radius_m));
    } else if (ob.kind == ObstacleKind::polygon) {
      for (std::size_t k = 0; k < p.size(); ++k) {
        best = std::min(best, ray_segment(o, d, p[k], p[(k + 1) % p.size()]));
      }
    } else {
      for (std::size_t k = 1; k < p.size(); ++k) {
        best = std::min(best, ray_capsule(o, d, p[k - 1], p[k], 0.5 * ob.thickness_m));
      }
    }
  }
  return best <= range ? best : kNoHit;
}

// Checks a world fan from fan.origin against the brute force on every beam, at every SIMD level
// this CPU has (scalar: the arcs one primitive at a time; the others: vectorised arcs).
void expect_fan_exact(const WorldConfig& c, const World& world, const RayFan& fan,
                      FanScratch& scratch, const char* what, int trial) {
  prepare_directions(fan, scratch);
  const std::vector<Vec2> directions = scratch.directions;
  std::vector<double> out(static_cast<std::size_t>(fan.beams));
  for (const SimdLevel level : supported_simd_levels()) {
    world.raycast_fan(fan, directions, scratch, out, level);
    for (int k = 0; k < fan.beams; ++k) {
      ASSERT_EQ(out[k], kernel_raycast(c, fan.origin, directions[k], fan.max_range_m))
          << what << " trial " << trial << " beam " << k << " at " << to_string(level);
    }
  }
}

TEST(FastAngle, Atan2WithinItsBoundEverywhere) {
  double worst = 0.0;
  // Dense over the circle (every octant and its edges), and random magnitudes.
  for (int i = 0; i <= 400000; ++i) {
    const double a = -kPi + 2.0 * kPi * i / 400000.0;
    const double x = std::cos(a), y = std::sin(a);
    worst = std::max(worst, std::abs(fast_atan2(y, x) - std::atan2(y, x)));
  }
  Rng rng(5);
  for (int i = 0; i < 200000; ++i) {
    const double s = std::pow(10.0, rng.uniform(-8.0, 6.0));
    const double x = s * rng.uniform(-1.0, 1.0), y = s * rng.uniform(-1.0, 1.0);
    worst = std::max(worst, std::abs(fast_atan2(y, x) - std::atan2(y, x)));
  }
  EXPECT_LT(worst, kFastAtan2MaxError_rad);
  EXPECT_LT(worst, 0.5 * kArcMargin_rad);
  EXPECT_GT(worst, 1e-9);  // it is an approximation: the margin is what makes the arcs safe
  EXPECT_EQ(fast_atan2(0.0, 0.0), 0.0);
  EXPECT_NEAR(fast_atan2(0.0, -1.0), kPi, kFastAtan2MaxError_rad);
  EXPECT_NEAR(fast_atan2(-1.0, 0.0), -0.5 * kPi, kFastAtan2MaxError_rad);
}

TEST(FanCulling, RandomWorldsOfManySeedsEqualTheExactBruteForce) {
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    Rng rng(seed);
    WorldConfig c = testing::random_world(rng, 60, 25.0);
    if (seed % 2 == 0) c.bounds = Bounds{Vec2(-3, -3), Vec2(28, 28)};
    const World world(c);
    FanScratch scratch;
    for (int trial = 0; trial < 25; ++trial) {
      // Half the origins just outside a random obstacle's surface (near-tangent beams, arcs wide
      // as seen from close by), the others anywhere.
      Vec2 origin(rng.uniform(-2, 27), rng.uniform(-2, 27));
      if (trial % 2 == 0) {
        const ObstacleConfig& ob = c.obstacles[static_cast<std::size_t>(rng.uniform() * 60)];
        const Vec2 anchor = ob.kind == ObstacleKind::disc ? ob.center : ob.points[0];
        const double a = rng.uniform(-kPi, kPi);
        const Vec2 u(std::cos(a), std::sin(a));
        const double reach = ob.kind == ObstacleKind::disc   ? ob.radius_m
                             : ob.kind == ObstacleKind::wall ? 0.5 * ob.thickness_m
                                                             : 0.0;
        origin = anchor + (reach + std::pow(10.0, rng.uniform(-6.0, 0.0))) * u;
      }
      if (world.contains(origin)) continue;
      expect_fan_exact(c, world, testing::random_fan(rng, origin), scratch, "random", trial);
    }
  }
}

TEST(FanCulling, BeamsGrazingTheArcEdgesStillHit) {
  Rng rng(99);
  FanScratch scratch;
  int grazing_hits = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    RayFan fan = testing::random_fan(rng, Vec2(rng.uniform(-5, 5), rng.uniform(-5, 5)));
    prepare_directions(fan, scratch);
    const int k = static_cast<int>(rng.uniform() * fan.beams);
    const Vec2 d = scratch.directions[static_cast<std::size_t>(k)];
    const Vec2 n(-d.y(), d.x());
    const double t = rng.uniform(0.3, 0.9) * fan.max_range_m;
    const double side = rng.uniform() < 0.5 ? -1.0 : 1.0;
    const Vec2 p = fan.origin + t * d;  // the point beam k grazes
    const double r = rng.uniform(0.05, 2.0);
    WorldConfig c;
    switch (trial % 3) {
      case 0:  // a disc the beam touches within a hair of its tangent
        c.obstacles.push_back(testing::make_disc(p + side * r * (1.0 - 1e-12) * n, r));
        break;
      case 1: {  // a polygon with a vertex on the beam, the rest off to one side
        const Vec2 e(std::cos(rng.uniform(-kPi, kPi)), std::sin(rng.uniform(-kPi, kPi)));
        const Vec2 q = p + side * r * n + r * e, s = p + side * 0.5 * r * n - r * e;
        if (std::abs((q - p).x() * (s - p).y() - (q - p).y() * (s - p).x()) < 1e-3) continue;
        c.obstacles.push_back(testing::make_polygon({p, q, s}));
        break;
      }
      default:  // a wall whose round end the beam grazes
        c.obstacles.push_back(testing::make_wall(
            {p + side * r * (1.0 - 1e-12) * n, p + side * r * n + Vec2(rng.uniform(-2, 2), 2.0)},
            2.0 * r));
        break;
    }
    if (!validate(c).empty()) continue;
    const World world(c);
    if (world.contains(fan.origin)) continue;
    grazing_hits += kernel_raycast(c, fan.origin, d, fan.max_range_m) <= fan.max_range_m;
    expect_fan_exact(c, world, fan, scratch, "grazing", trial);
  }
  EXPECT_GT(grazing_hits, 1000);  // the beams built to graze mostly do hit
}

TEST(FanCulling, BodyFansEqualTheExactBruteForce) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    Rng rng(1000 + seed);
    std::vector<Vec2> centres;
    std::vector<double> radii;
    for (int i = 0; i < 150; ++i) {
      centres.emplace_back(rng.uniform(0, 30), rng.uniform(0, 30));
      radii.push_back(rng.uniform(0.1, 0.7));
    }
    BodyIndex bodies(rng.uniform(0.8, 5.0));
    bodies.build(centres, radii);
    FanScratch scratch;
    for (int trial = 0; trial < 20; ++trial) {
      const int own = static_cast<int>(rng.uniform() * 150);
      // From a body's centre (a lidar), from just outside another body (grazing beams) or from
      // inside one (every beam reads 0).
      Vec2 origin = centres[own];
      if (trial % 5 == 4) {
        const int other = (own + 1) % 150;
        origin = centres[other] + rng.uniform(0.0, 0.99) * radii[other] * Vec2(0.6, 0.8);
      } else if (trial % 2 == 1) {
        const int other = (own + 1) % 150;
        const double a = rng.uniform(-kPi, kPi);
        origin = centres[other] + (radii[other] + std::pow(10.0, rng.uniform(-6.0, -1.0))) *
                                      Vec2(std::cos(a), std::sin(a));
      }
      const RayFan fan = testing::random_fan(rng, origin);
      prepare_directions(fan, scratch);
      const std::vector<Vec2> directions = scratch.directions;
      for (const SimdLevel level : supported_simd_levels()) {
        std::vector<double> out(static_cast<std::size_t>(fan.beams), kNoHit);
        bodies.raycast_fan(fan, directions, own, scratch, out, level);
        for (int k = 0; k < fan.beams; ++k) {
          double brute = kNoHit;
          for (int i = 0; i < 150; ++i) {
            if (i != own)
              brute = std::min(brute, ray_disc(origin, directions[k], centres[i], radii[i]));
          }
          ASSERT_EQ(out[k], brute <= fan.max_range_m ? brute : kNoHit)
              << "seed " << seed << " trial " << trial << " beam " << k << " at "
              << to_string(level);
        }
      }
    }
  }
}

}  // namespace
}  // namespace fleetform::world
