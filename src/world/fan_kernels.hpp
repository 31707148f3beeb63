#pragma once
// The vectorised arc kernels of the ray fans (private to the world area): for every gathered
// candidate at once, the arc of directions it covers from the fan's origin (the same formulas as
// disc_arc and capsule_arc, ray_fan.hpp) turned into the beams it may meet. Compiled for SSE2,
// AVX2 and AVX-512F, run at the level asked for; every operation is lane by lane with no
// contracted a * b + c, so every level gives the same bits. The beams' exact tests stay the
// scalar kernels of primitives.hpp: an arc only decides which beams are tested, and it is
// conservative, so the ranges are those of the scalar fan bit for bit.
#include "fleetform/common/simd.hpp"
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

/// The beams of every disc candidate (centre a, radius): empty beyond the range, every beam when
/// the origin is inside. @pre level != SimdLevel::scalar and simd_supported(level).
void disc_beams(SimdLevel level, const FanFrame& frame, FanCandidates& discs);
/// The same for segment (radius 0) and capsule candidates [a, b]. @pre the origin outside each.
void segment_beams(SimdLevel level, const FanFrame& frame, FanCandidates& segments);

}  // namespace fleetform::world::detail
