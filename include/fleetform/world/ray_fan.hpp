#pragma once
// A fan of rays from one origin (a lidar scan): beam k along angle first + k * increment. Instead
// of walking the index once per beam, a fan gathers the primitives within range once and casts
// each only along the beams inside the arc it covers as seen from the origin; every beam test is
// the same exact kernel as a single ray cast, so a fan gives the same ranges as one raycast()
// per beam. The scratch holds every buffer, sized once (reserve), so a fan does not allocate.
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "fleetform/common/types.hpp"

namespace fleetform::world {

struct FanScratch {
  std::vector<Vec2> directions;           // per beam, unit
  std::vector<std::uint32_t> candidates;  // gathered primitive codes
  std::vector<std::uint32_t> stamp;       // per primitive: the epoch it was last gathered in
  std::uint32_t epoch = 0;

  /// Sizes the buffers for `beams` beams and `primitives` primitives (a World's or a BodyIndex's).
  void reserve(std::size_t beams, std::size_t primitives);
  /// A new gathering pass over `primitives` primitives: returns the epoch to stamp with.
  std::uint32_t next_epoch(std::size_t primitives);
};

/// The fan's geometry: beams at first_angle_rad + k increment_rad, k < beams, cast up to max_range.
struct RayFan {
  Vec2 origin = Vec2::Zero();
  double first_angle_rad = 0.0;
  double increment_rad = 0.0;  // > 0
  int beams = 0;
  double max_range_m = 0.0;
};

/// Fills scratch.directions with the beams' unit vectors (cos, sin of each angle).
void prepare_directions(const RayFan& fan, FanScratch& scratch);

/// Calls f(k) for every beam k whose angle lies in the arc [start, start + width] (rad, any
/// start; width >= 2 pi means every beam). The arc is widened by 1e-9 rad so that a beam exactly
/// on its edge is tested (the test itself is exact).
template <class F>
void for_each_beam_in_arc(const RayFan& fan, double start_rad, double width_rad, F&& f) {
  const double two_pi = 2.0 * kPi;
  if (width_rad >= two_pi - 1e-9) {
    for (int k = 0; k < fan.beams; ++k) f(k);
    return;
  }
  double a0 = std::fmod(start_rad - fan.first_angle_rad - 1e-9, two_pi);
  if (a0 < 0.0) a0 += two_pi;
  const double w = width_rad + 2e-9;
  int last_done = -1;
  // The arc relative to the first beam, [a0, a0 + w], and its copy one turn earlier.
  for (double shift : {-two_pi, 0.0}) {
    const double lo = (a0 + shift) / fan.increment_rad, hi = (a0 + shift + w) / fan.increment_rad;
    if (hi < 0.0 || lo > fan.beams - 1) continue;
    const int k0 = std::max(static_cast<int>(std::ceil(std::max(lo, 0.0))), last_done + 1);
    const int k1 = std::min(static_cast<int>(std::floor(hi)), fan.beams - 1);
    for (int k = k0; k <= k1; ++k) f(k);
    if (k1 >= k0) last_done = k1;
  }
}

/// The arc of directions from o that can meet the disc (c, r): [start, start + width]. Returns
/// false when the disc cannot be hit within max_range (o inside is the caller's case).
bool disc_arc(const Vec2& o, const Vec2& c, double r, double max_range_m, double& start_rad,
              double& width_rad);
/// The arc of directions from o that can meet the capsule around [a, b] of radius r (a segment
/// when r = 0); false when it lies beyond max_range. @pre o outside the capsule.
bool capsule_arc(const Vec2& o, const Vec2& a, const Vec2& b, double r, double max_range_m,
                 double& start_rad, double& width_rad);

}  // namespace fleetform::world
