#pragma once
// The vectorised arc kernels of the ray fans (private to the world area): for every gathered
// candidate at once, the arc of directions it covers from the fan's origin (the same formulas as
// disc_arc and capsule_arc, ray_fan.hpp) turned into the beams it may meet. Compiled for SSE2,
// AVX2 and AVX-512F, run at the level asked for; every operation is lane by lane with no
// contracted a * b + c, so every level gives the same bits. The beams' exact tests stay the
// scalar kernels of primitives.hpp: an arc only decides which beams are tested, and it is
// conservative, so the ranges are those of the scalar fan bit for bit.
#include <algorithm>
#include <span>

#include "fleetform/common/simd.hpp"
#include "fleetform/world/primitives.hpp"
#include "fleetform/world/ray_fan.hpp"

namespace fleetform::world::detail {

/// A fan as the kernels see it: origin, range, and the first beam's angle wrapped into [0, 2 pi).
struct FanFrame {
  double ox = 0.0, oy = 0.0, range_m = 0.0;
  double first_rad = 0.0;  // in [0, 2 pi)
  double increment_rad = 1.0;
  double beams = 0.0;
};

FanFrame make_frame(const RayFan& fan);

/// An outer wall (the rectangle [min, max]) seen from o inside it.
struct BoundsFrame {
  double ox = 0.0, oy = 0.0, min_x = 0.0, min_y = 0.0, max_x = 0.0, max_y = 0.0;
};

/// The distance from o to the outer wall along the unit direction (dx, dy), as World::raycast
/// computes it: per axis the side the beam heads to, (side - o) / d; the nearer axis.
inline double bounds_distance(const BoundsFrame& f, double dx, double dy) {
  double best = kNoHit;
  if (dx > 0.0) best = std::min(best, (f.max_x - f.ox) / dx);
  if (dx < 0.0) best = std::min(best, (f.min_x - f.ox) / dx);
  if (dy > 0.0) best = std::min(best, (f.max_y - f.oy) / dy);
  if (dy < 0.0) best = std::min(best, (f.min_y - f.oy) / dy);
  return best;
}

/// out[k] = bounds_distance along directions[k] for every beam, vectors of beams at once (the
/// same bits). @pre level != SimdLevel::scalar and simd_supported(level), sizes equal.
void bounds_beams(SimdLevel level, const BoundsFrame& frame, std::span<const Vec2> directions,
                  std::span<double> out);

/// The beams of every disc candidate (centre a, radius): empty beyond the range, every beam when
/// the origin is inside. @pre level != SimdLevel::scalar and simd_supported(level).
void disc_beams(SimdLevel level, const FanFrame& frame, FanCandidates& discs);
/// The same for segment (radius 0) and capsule candidates [a, b]. @pre the origin outside each.
void segment_beams(SimdLevel level, const FanFrame& frame, FanCandidates& segments);

}  // namespace fleetform::world::detail
