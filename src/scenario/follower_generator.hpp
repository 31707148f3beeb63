#pragma once
// `followers: {count: n, layout: ring | cluster | random, ...}`: n followers placed by a seeded
// rule instead of listed one by one, so that the formation size can be a study parameter.
#include <string>
#include <vector>

#include "fleetform/common/config_error.hpp"
#include "fleetform/common/named_enum.hpp"
#include "fleetform/scenario/scenario.hpp"

namespace fleetform::scenario {

enum class FollowerLayout {
  ring,     // evenly on a circle around the leader, facing along the circle
  cluster,  // on a tight jittered grid beside the leader (the paper's Fig. 4 start)
  random,   // uniform in a square around the leader, kept apart
};

}  // namespace fleetform::scenario

template <>
struct fleetform::EnumNames<fleetform::scenario::FollowerLayout> {
  static constexpr std::array values = {
      std::pair{scenario::FollowerLayout::ring, std::string_view("ring")},
      std::pair{scenario::FollowerLayout::cluster, std::string_view("cluster")},
      std::pair{scenario::FollowerLayout::random, std::string_view("random")}};
};

namespace fleetform::scenario {

struct FollowerGenerator {
  int count = 3;
  FollowerLayout layout = FollowerLayout::ring;
  /// m: ring radius (ring), square half-width (random); 0 = from the formation (1.5 rho for the
  /// ring, 2 rho + 2 m for random).
  double radius = 0.0;
  /// Error keys: count (1..100000), layout, radius (>= 0, finite).
  void validate(ConfigErrors& errors) const;
};

template <class A>
void fields(A& a, FollowerGenerator& g) {
  a("count", g.count);
  a("layout", g.layout);
  a("radius", g.radius);
}

/// The followers of `generator` around the leader's start, from the scenario's defaults and seed.
/// @throws std::runtime_error when the random layout cannot keep the bodies apart.
std::vector<RobotSpec> generate_followers(const FollowerGenerator& generator, const Scenario& sc,
                                          const RobotSpec& defaults);

}  // namespace fleetform::scenario
