// Holonomic-point convergence (docs/design.md §4): points integrated under dp/dt = field
// (Euler, 10 ms) reach the 5 % formation criterion, and once their bodies have separated they
// never overlap again. Each point is its own body centre (d = 0), body radius 0.55 m.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "fleetform/common/rng.hpp"
#include "fleetform/formation/fields.hpp"
#include "fleetform/formation/metrics.hpp"
#include "formation_test_world.hpp"

namespace fleetform::formation {
namespace {

using testing::TestWorld;

struct RunResult {
  double time_to_formation_s = NAN;
  double min_distance_after_separation_m = INFINITY;
  double separation_time_s = NAN;
  double final_radius_error_max_m = NAN;
};

RunResult run(int n, bool clustered, std::uint64_t seed, double duration_s) {
  Rng rng(seed);
  const Vec2 centre(1.6, 1.7);  // paper Fig. 4a leader
  TestWorld w(centre, 0.0);     // point leader without body
  w.lookahead = 0.0;
  for (int k = 0; k < n; ++k) {
    const Vec2 p =
        clustered ? Vec2(1.0 + rng.uniform(-0.05, 0.05), 1.0 + rng.uniform(-0.05, 0.05))
                  : Vec2(centre.x() + rng.uniform(-4.0, 4.0), centre.y() + rng.uniform(-4.0, 4.0));
    w.add_follower(p, p, 0.55);
  }
  std::vector<int> ids;
  for (int id = 1; id <= n; ++id) ids.push_back(id);
  std::vector<Vec2> vel(static_cast<std::size_t>(n));
  const double dt = 0.01;
  FormationTracker tracker(target_radius(w.config.spacing, n), w.config.spacing);
  ContactMonitor contacts(static_cast<std::size_t>(n) + 1, 0.55);
  RunResult result;
  bool separated = false;
  const int steps = static_cast<int>(std::lround(duration_s / dt));
  for (int step = 0; step <= steps; ++step) {
    const double t = step * dt;
    const std::span<const Vec2> followers(w.points.data() + 1, static_cast<std::size_t>(n));
    tracker.add(t, followers, centre);
    const ContactMonitor::Tick tick = contacts.add(w.axles, w.radii);
    if (!separated && tick.overlapping_pairs == 0) {
      separated = true;
      result.separation_time_s = t;
    }
    if (separated) {
      result.min_distance_after_separation_m =
          std::min(result.min_distance_after_separation_m, tick.min_distance_m);
    }
    const FieldContext ctx = w.context();
    desired_point_velocities(ctx, ids, {}, {}, vel);
    for (int k = 0; k < n; ++k) {
      w.points[static_cast<std::size_t>(k + 1)] += dt * vel[static_cast<std::size_t>(k)];
      w.axles[static_cast<std::size_t>(k + 1)] = w.points[static_cast<std::size_t>(k + 1)];
    }
  }
  result.time_to_formation_s = tracker.time_to_formation_s();
  result.final_radius_error_max_m = tracker.last().radius_error_max_m;
  return result;
}

TEST(FormationConvergence, HolonomicPointsReachFormationWithoutBodyOverlap) {
  const bool sanitizer = std::getenv("FLEETFORM_SANITIZER_BUILD") != nullptr;
  const int seeds = sanitizer ? 2 : 5;
  const double duration_s = 60.0;
  for (int n = 2; n <= 8; ++n) {
    for (const bool clustered : {true, false}) {
      for (int s = 0; s < seeds; ++s) {
        const RunResult r = run(n, clustered, 100 + static_cast<std::uint64_t>(s), duration_s);
        std::printf(
            "n=%d %s seed=%d: formed at %.2f s, separated at %.2f s, min body distance "
            "after %.3f m, final radius error %.2e m\n",
            n, clustered ? "clustered" : "random", s, r.time_to_formation_s, r.separation_time_s,
            r.min_distance_after_separation_m, r.final_radius_error_max_m);
        EXPECT_LT(r.time_to_formation_s, 30.0) << n << " " << clustered << " " << s;
        EXPECT_LT(r.separation_time_s, 5.0);
        // After separation the bodies (radius 0.55) never overlap again.
        EXPECT_GE(r.min_distance_after_separation_m, 1.1);
        // n = 2 is a degenerate equilibrium: an angular offset eps from the opposite position
        // shortens the side only by O(eps^2), so the pair repulsion restoring it is quadratic
        // and the last millimetres decay slowly (observed 1.5-2.3 mm at 60 s); n >= 3 decays
        // exponentially (observed 1e-8 m and below).
        EXPECT_LT(r.final_radius_error_max_m, n == 2 ? 5e-3 : 1e-6);
      }
    }
  }
}

}  // namespace
}  // namespace fleetform::formation
