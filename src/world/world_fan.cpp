// World::raycast_fan: one gathering of the primitives within range, then each primitive cast
// along the beams of the arc it covers (ray_fan.hpp).
#include <algorithm>
#include <optional>
#include <stdexcept>
#include <string>

#include "fleetform/world/world.hpp"
#include "world/fan_kernels.hpp"

namespace fleetform::world {

void World::raycast_fan(const RayFan& fan, std::span<const Vec2> directions, FanScratch& scratch,
                        std::span<double> out) const {
  raycast_fan(fan, directions, scratch, out, simd_level());
}

void World::raycast_fan(const RayFan& fan, std::span<const Vec2> directions, FanScratch& scratch,
                        std::span<double> out, SimdLevel level) const {
  const std::size_t beams = static_cast<std::size_t>(std::max(fan.beams, 0));
  if (directions.size() != beams || out.size() != beams || !(fan.increment_rad > 0.0)) {
    throw std::invalid_argument(
        "World::raycast_fan: directions and out must hold one value per beam");
  }
  if (level != SimdLevel::scalar && !simd_supported(level)) {
    throw std::invalid_argument("World::raycast_fan: this CPU lacks SIMD level " +
                                std::string(to_string(level)));
  }
  const Vec2& o = fan.origin;
  const double range = fan.max_range_m;
  if (contains(o)) {
    std::fill(out.begin(), out.end(), 0.0);
    return;
  }
  // The outer wall first (raycast's per-axis sides: one beam after another, or lanes of beams at
  // once, the same bits), then the map.
  if (config_.bounds) {
    const Bounds& b = *config_.bounds;
    const detail::BoundsFrame frame{o.x(), o.y(), b.min.x(), b.min.y(), b.max.x(), b.max.y()};
    if (level != SimdLevel::scalar) {
      detail::bounds_beams(level, frame, directions, out);
    } else {
      for (std::size_t k = 0; k < beams; ++k) {
        out[k] = detail::bounds_distance(frame, directions[k].x(), directions[k].y());
      }
    }
  } else {
    std::fill(out.begin(), out.end(), kNoHit);
  }
  if (map_) {
    for (std::size_t k = 0; k < beams; ++k) {
      out[k] = std::min(out[k], map_->raycast(o, directions[k], std::min(range, out[k])));
    }
  }
  if (nx_ > 0 && range >= 0.0) {
    const std::uint32_t epoch = scratch.next_epoch(primitive_count());
    // The vectorised arcs take the candidates as structure of arrays, written as they are found.
    const bool vectorised = level != SimdLevel::scalar;
    scratch.discs.ensure(discs_.size());
    scratch.segments.ensure(segments_.size());
    scratch.discs.clear();
    scratch.segments.clear();
    const Vec2 hi = lo_ + Vec2(nx_ * cell_, ny_ * cell_);
    if (o.x() + range >= lo_.x() && o.y() + range >= lo_.y() && o.x() - range <= hi.x() &&
        o.y() - range <= hi.y()) {
      const int x0 = cell_x(o.x() - range), x1 = cell_x(o.x() + range);
      const int y0 = cell_y(o.y() - range), y1 = cell_y(o.y() + range);
      // Only the cells that reach into the range's circle: a primitive point within range lies
      // in such a cell, and the primitive is listed in every cell its bounding box overlaps.
      const double reach2 = range * range;
      for (int y = y0; y <= y1; ++y) {
        const double cy = lo_.y() + y * cell_;
        const double dy = std::max({0.0, cy - o.y(), o.y() - (cy + cell_)});
        for (int x = x0; x <= x1; ++x) {
          const double cx = lo_.x() + x * cell_;
          const double dx = std::max({0.0, cx - o.x(), o.x() - (cx + cell_)});
          if (dx * dx + dy * dy > reach2 * (1.0 + 1e-9)) continue;
          for_each_in_cell(x, y, [&](std::uint32_t e) {
            const std::uint32_t kind = e & kKindMask, i = e & ~kKindMask;
            if (kind == kArea) return;
            const std::size_t id = kind == kDisc ? i : discs_.size() + i;
            if (scratch.stamp[id] == epoch) return;
            scratch.stamp[id] = epoch;
            if (!vectorised) {
              scratch.candidates.push_back(e);
            } else if (kind == kDisc) {
              scratch.discs.push(i, discs_[i].center, discs_[i].center, discs_[i].radius);
            } else {
              scratch.segments.push(i, segments_[i].a, segments_[i].b, segments_[i].radius);
            }
          });
        }
      }
    }
    if (level != SimdLevel::scalar) {
      cast_candidates(fan, directions, scratch, out, level);
    } else {
      cast_candidates_scalar(fan, directions, scratch, out);
    }
  }
  for (double& r : out) {
    if (!(r <= range)) r = kNoHit;
  }
}

void World::cast_candidates(const RayFan& fan, std::span<const Vec2> directions,
                            FanScratch& scratch, std::span<double> out, SimdLevel level) const {
  // The candidates (gathered as structure of arrays), their beams from the vectorised arcs, then
  // each primitive's exact kernel on those beams (the same tests and skips as the scalar loop
  // below).
  FanCandidates& dc = scratch.discs;
  FanCandidates& sc = scratch.segments;
  const detail::FanFrame frame = detail::make_frame(fan);
  detail::disc_beams(level, frame, dc);
  detail::segment_beams(level, frame, sc);
  const Vec2& o = fan.origin;
  for (std::size_t n = 0; n < dc.size; ++n) {
    if (dc.last[n] < dc.first[n] && dc.wrap_end[n] < 0.0) continue;  // no beam: most of them
    const double near = dc.near_m[n];
    const Disc& c = discs_[dc.code[n]];
    std::optional<DiscRays> rays;
    for_each_candidate_beam(dc, n, [&](int k) {
      if (out[k] <= near) return;
      if (!rays) rays.emplace(o, c.center, c.radius);
      out[k] = std::min(out[k], rays->hit(directions[k]));
    });
  }
  for (std::size_t n = 0; n < sc.size; ++n) {
    if (sc.last[n] < sc.first[n] && sc.wrap_end[n] < 0.0) continue;
    const double near = sc.near_m[n];
    const Segment& g = segments_[sc.code[n]];
    if (g.radius > 0.0) {
      std::optional<CapsuleRays> rays;
      for_each_candidate_beam(sc, n, [&](int k) {
        if (out[k] <= near) return;
        if (!rays) rays.emplace(o, g.a, g.b, g.radius);
        out[k] = std::min(out[k], rays->hit(directions[k]));
      });
    } else {
      std::optional<SegmentRays> rays;
      for_each_candidate_beam(sc, n, [&](int k) {
        if (out[k] <= near) return;
        if (!rays) rays.emplace(o, g.a, g.b);
        out[k] = std::min(out[k], rays->hit(directions[k]));
      });
    }
  }
}

void World::cast_candidates_scalar(const RayFan& fan, std::span<const Vec2> directions,
                                   FanScratch& scratch, std::span<double> out) const {
  const Vec2& o = fan.origin;
  const double range = fan.max_range_m;
  // A beam whose best hit so far is nearer than every point of a primitive keeps it: skipping
  // its exact test there changes nothing (arc.near_m is below any hit the test can compute).
  // The beams' tests share the primitive's terms that do not depend on the direction
  // (primitives.hpp: the same values as ray_disc, ray_segment, ray_capsule), computed at the
  // first beam that needs them.
  for (const std::uint32_t e : scratch.candidates) {
    const std::uint32_t i = e & ~kKindMask;
    BeamArc arc;
    if ((e & kKindMask) == kDisc) {
      const Disc& c = discs_[i];
      if (!disc_arc(o, c.center, c.radius, range, arc)) continue;
      std::optional<DiscRays> rays;
      for_each_beam_in_arc(fan, arc.start_rad, arc.width_rad, [&](int k) {
        if (out[k] <= arc.near_m) return;
        if (!rays) rays.emplace(o, c.center, c.radius);
        out[k] = std::min(out[k], rays->hit(directions[k]));
      });
    } else {
      const Segment& g = segments_[i];
      if (!capsule_arc(o, g.a, g.b, g.radius, range, arc)) continue;
      if (g.radius > 0.0) {
        std::optional<CapsuleRays> rays;
        for_each_beam_in_arc(fan, arc.start_rad, arc.width_rad, [&](int k) {
          if (out[k] <= arc.near_m) return;
          if (!rays) rays.emplace(o, g.a, g.b, g.radius);
          out[k] = std::min(out[k], rays->hit(directions[k]));
        });
      } else {
        std::optional<SegmentRays> rays;
        for_each_beam_in_arc(fan, arc.start_rad, arc.width_rad, [&](int k) {
          if (out[k] <= arc.near_m) return;
          if (!rays) rays.emplace(o, g.a, g.b);
          out[k] = std::min(out[k], rays->hit(directions[k]));
        });
      }
    }
  }
}

}  // namespace fleetform::world
