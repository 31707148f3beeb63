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

#include "fleetform/common/simd.hpp"
#include "fleetform/common/types.hpp"

namespace fleetform::world {

/// The primitives a fan gathered, as structure of arrays for the vectorised arc kernels
/// (fan_kernels.cpp): per candidate its code (the caller's number for it), its ends a and b (a
/// disc: its centre in both) and radius; the kernels write the beams it may meet, [0, wrap_end]
/// and [first, last] (integers held as doubles, empty when the end is below the start), and the
/// lower bound on its distance (BeamArc::near_m). Grown by ensure() only, so a fan does not
/// allocate once its scratch is reserved.
struct FanCandidates {
  std::size_t size = 0;
  std::vector<std::uint32_t> code;
  std::vector<double> ax, ay, bx, by, radius;
  std::vector<double> near_m, first, last, wrap_end;

  /// Room for n candidates plus the padding of one vector (zeros, never read back).
  void ensure(std::size_t n);
  void clear() { size = 0; }
  void push(std::uint32_t c, const Vec2& a, const Vec2& b, double r) {
    code[size] = c;
    ax[size] = a.x();
    ay[size] = a.y();
    bx[size] = b.x();
    by[size] = b.y();
    radius[size] = r;
    ++size;
  }
};

struct FanScratch {
  std::vector<Vec2> directions;           // per beam, unit
  std::vector<std::uint32_t> candidates;  // gathered primitive codes
  std::vector<std::uint32_t> stamp;       // per primitive: the epoch it was last gathered in
  std::uint32_t epoch = 0;
  // prepare_rotated_directions' cache: the beams' unit vectors relative to the heading, for the
  // key (first offset, increment, beams) they were computed for.
  std::vector<Vec2> offsets;
  double offsets_first_rad = std::nan("");
  double offsets_increment_rad = std::nan("");
  int offsets_beams = -1;
  // The candidates of the vectorised fans (every SIMD level but scalar): discs and bodies, and
  // segments and capsules.
  FanCandidates discs, segments;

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

/// The same for a fan fixed to a heading (a lidar on a robot): fan.first_angle_rad is
/// heading_rad + first_offset_rad. The unit vectors of the offsets first_offset_rad +
/// k fan.increment_rad are computed once and kept in the scratch while the key (offset,
/// increment, beams) stays the same, and each scan rotates them by the heading's one sine and
/// cosine: directions within a few ulp of prepare_directions' (not bit for bit), which is far
/// inside the margin of the arcs (kArcMargin_rad). No allocation once reserved for fan.beams.
void prepare_rotated_directions(const RayFan& fan, double heading_rad, double first_offset_rad,
                                FanScratch& scratch);

/// Calls f(k) for every beam k a candidate of FanCandidates may meet (after the arc kernels).
template <class F>
void for_each_candidate_beam(const FanCandidates& c, std::size_t i, F&& f) {
  const int wrap_end = static_cast<int>(c.wrap_end[i]);
  for (int k = 0; k <= wrap_end; ++k) f(k);
  const int last = static_cast<int>(c.last[i]);
  for (int k = static_cast<int>(c.first[i]); k <= last; ++k) f(k);
}

/// Widening of every arc of disc_arc and capsule_arc on each side (rad): more than the error of
/// the cheap angles they are computed with (fast_angle.hpp) and of the beams' angles.
inline constexpr double kArcMargin_rad = 1e-6;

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
  // The start relative to the first beam, in [0, 2 pi): a few steps for the angles of a scan
  // (arcs start within [-2 pi, pi], headings are wrapped), fmod only for far-off ones.
  double a0 = start_rad - fan.first_angle_rad - 1e-9;
  if (!(std::abs(a0) < 8.0 * two_pi)) a0 = std::fmod(a0, two_pi);
  while (a0 < 0.0) a0 += two_pi;
  while (a0 >= two_pi) a0 -= two_pi;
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

/// Where a primitive can be met from a fan's origin: the arc of directions [start, start +
/// width] (rad) that contains every direction meeting it, and a lower bound on the distance of
/// its every point (below the true one by a relative 1e-6, so that a hit the exact ray test
/// computes is never below it; <= 0 when the origin may be inside).
struct BeamArc {
  double start_rad = 0.0;
  double width_rad = 0.0;
  double near_m = 0.0;
};

/// The arc of directions from o that can meet the disc (c, r): a conservative one, containing
/// the exact arc (the tangents' directions) and at most a few kArcMargin_rad wider. Returns false
/// when the disc cannot be hit within max_range (o inside is the caller's case: the full circle).
bool disc_arc(const Vec2& o, const Vec2& c, double r, double max_range_m, BeamArc& arc);
/// The arc of directions from o that can meet the capsule around [a, b] of radius r (a segment
/// when r = 0), conservative as disc_arc's; false when it lies beyond max_range.
/// @pre o outside the capsule.
bool capsule_arc(const Vec2& o, const Vec2& a, const Vec2& b, double r, double max_range_m,
                 BeamArc& arc);

}  // namespace fleetform::world
