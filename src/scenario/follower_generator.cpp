#include "follower_generator.hpp"

#include <cmath>
#include <stdexcept>

#include "fleetform/common/rng.hpp"
#include "fleetform/common/types.hpp"
#include "fleetform/formation/formation_config.hpp"

namespace fleetform::scenario {

void FollowerGenerator::validate(ConfigErrors& errors) const {
  require(errors, count >= 1 && count <= 100000, "count", "must be between 1 and 100000 followers");
  require(errors, !to_string(layout).empty(), "layout",
          "must be " + enum_choices<FollowerLayout>());
  require(errors, std::isfinite(radius) && radius >= 0.0 && radius <= 1e6, "radius",
          "must be between 0 (automatic) and 1e6 m");
}

std::vector<RobotSpec> generate_followers(const FollowerGenerator& g, const Scenario& sc,
                                          const RobotSpec& defaults) {
  const Vec2 centre =
      sc.leader ? Vec2(sc.leader->robot.start.x(), sc.leader->robot.start.y()) : Vec2::Zero();
  const double rho = formation::target_radius(sc.formation.spacing, std::max(g.count, 2));
  const double body = defaults.params.body_radius;
  // Stream 1 << 23 of the scenario seed: independent of the controllers' and sensors' streams.
  Rng rng(Rng::derive_seed(sc.seed, 1u << 23));
  std::vector<RobotSpec> out;
  out.reserve(g.count);
  auto add = [&](double x, double y, double theta) {
    RobotSpec f = defaults;
    f.name = "follower" + std::to_string(out.size() + 1);
    f.start = Vec3(x, y, theta);
    out.push_back(std::move(f));
  };
  switch (g.layout) {
    case FollowerLayout::ring: {
      const double r = g.radius > 0.0 ? g.radius : 1.5 * rho;
      for (int k = 0; k < g.count; ++k) {
        const double a = 2.0 * kPi * k / g.count;
        add(centre.x() + r * std::cos(a), centre.y() + r * std::sin(a), a + 0.5 * kPi);
      }
      break;
    }
    case FollowerLayout::cluster: {
      const int columns = static_cast<int>(std::ceil(std::sqrt(double(g.count))));
      const double cell = 2.0 * body + 0.4;
      // Beside the leader, clear of its body: the cluster's near edge is rho + 1 m away.
      const Vec2 origin =
          centre - Vec2(rho + 1.0 + cell * (columns - 1), 0.5 * cell * (columns - 1));
      for (int k = 0; k < g.count; ++k) {
        const double jx = rng.uniform(-0.1, 0.1), jy = rng.uniform(-0.1, 0.1);
        const double theta = rng.uniform(-kPi, kPi);
        add(origin.x() + cell * (k % columns) + jx, origin.y() + cell * (k / columns) + jy, theta);
      }
      break;
    }
    case FollowerLayout::random: {
      const double half = g.radius > 0.0 ? g.radius : 2.0 * rho + 2.0;
      const double apart = 2.0 * body + 0.3;
      for (int k = 0; k < g.count; ++k) {
        bool placed = false;
        for (int attempt = 0; attempt < 10000 && !placed; ++attempt) {
          const Vec2 p = centre + Vec2(rng.uniform(-half, half), rng.uniform(-half, half));
          bool clear = (p - centre).norm() >= apart;
          for (const RobotSpec& other : out) {
            clear = clear && (p - other.start.head<2>()).norm() >= apart;
          }
          if (clear) {
            add(p.x(), p.y(), rng.uniform(-kPi, kPi));
            placed = true;
          }
        }
        if (!placed) {
          throw std::runtime_error("followers: cannot place " + std::to_string(g.count) +
                                   " followers " + std::to_string(apart) +
                                   " m apart in the square; give a larger radius");
        }
      }
      break;
    }
  }
  return out;
}

}  // namespace fleetform::scenario
