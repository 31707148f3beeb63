// The const queries of World: containment, signed distance with the nearest point, ray casting.
#include <algorithm>
#include <cmath>

#include "fleetform/world/world.hpp"

namespace fleetform::world {

double World::polygon_edge_distance(const Polygon& polygon, const Vec2& p, Vec2& point) const {
  double best = kNoHit;
  for (std::size_t k = 0; k < polygon.count; ++k) {
    const Vec2& a = vertices_[polygon.first + k];
    const Vec2& b = vertices_[polygon.first + (k + 1) % polygon.count];
    const Vec2 q = closest_on_segment(p, a, b);
    const double d = (p - q).norm();
    if (d < best) {
      best = d;
      point = q;
    }
  }
  return best;
}

bool World::inside_entry(std::uint32_t entry, const Vec2& p) const {
  const std::uint32_t i = entry & ~kKindMask;
  switch (entry & kKindMask) {
    case kDisc:
      return (p - discs_[i].center).squaredNorm() <= discs_[i].radius * discs_[i].radius;
    case kSegment: {
      const Segment& s = segments_[i];
      return s.radius > 0.0 &&
             (p - closest_on_segment(p, s.a, s.b)).squaredNorm() <= s.radius * s.radius;
    }
    default: {
      const Polygon& poly = polygons_[i];
      return point_in_polygon(p, std::span<const Vec2>(vertices_.data() + poly.first, poly.count));
    }
  }
}

bool World::contains(const Vec2& p) const {
  if (config_.bounds) {
    const Bounds& b = *config_.bounds;
    if (p.x() < b.min.x() || p.y() < b.min.y() || p.x() > b.max.x() || p.y() > b.max.y())
      return true;
  }
  if (map_ && map_->contains(p)) return true;
  if (nx_ == 0) return false;
  // An obstacle containing p has its box around p, so it is listed in p's cell (when p is in the
  // index rectangle at all).
  if (p.x() < lo_.x() || p.y() < lo_.y() || p.x() > lo_.x() + nx_ * cell_ ||
      p.y() > lo_.y() + ny_ * cell_) {
    return false;
  }
  bool inside = false;
  for_each_in_cell(cell_x(p.x()), cell_y(p.y()),
                   [&](std::uint32_t e) { inside = inside || inside_entry(e, p); });
  return inside;
}

NearestPoint World::nearest(const Vec2& p) const {
  NearestPoint best{kNoHit, p};
  auto offer = [&best](double d, const Vec2& q) {
    if (d < best.signed_distance_m) best = {d, q};
  };
  if (config_.bounds) {
    // Inside the rectangle: the distance to its nearest side; outside: minus the distance to it.
    const Bounds& b = *config_.bounds;
    const Vec2 clamped = p.cwiseMax(b.min).cwiseMin(b.max);
    if (clamped != p) {
      offer(-(p - clamped).norm(), clamped);
    } else {
      const double side[4] = {p.x() - b.min.x(), b.max.x() - p.x(), p.y() - b.min.y(),
                              b.max.y() - p.y()};
      const int k = static_cast<int>(std::min_element(side, side + 4) - side);
      Vec2 q = p;
      if (k == 0) q.x() = b.min.x();
      if (k == 1) q.x() = b.max.x();
      if (k == 2) q.y() = b.min.y();
      if (k == 3) q.y() = b.max.y();
      offer(side[k], q);
    }
  }
  if (map_) {
    const NearestPoint m = map_->nearest(p);
    offer(m.signed_distance_m, m.point);
  }
  if (nx_ == 0) return best;

  // Inside some obstacle: its (negative) signed distance; such obstacles are all in p's cell.
  const Vec2 hi = lo_ + Vec2(nx_ * cell_, ny_ * cell_);
  const Vec2 q = p.cwiseMax(lo_).cwiseMin(hi);  // p projected onto the index rectangle
  const int cx = cell_x(q.x()), cy = cell_y(q.y());
  if (q == p) {
    for_each_in_cell(cx, cy, [&](std::uint32_t e) {
      if (!inside_entry(e, p)) return;
      const std::uint32_t i = e & ~kKindMask;
      switch (e & kKindMask) {
        case kDisc: {
          const Disc& d = discs_[i];
          const Vec2 r = p - d.center;
          const double n = r.norm();
          // At the centre every direction is nearest: +x, for a deterministic answer.
          const Vec2 u = n > 0.0 ? Vec2(r / n) : Vec2(1.0, 0.0);
          offer(n - d.radius, d.center + d.radius * u);
          break;
        }
        case kSegment: {
          const Segment& s = segments_[i];
          const Vec2 c = closest_on_segment(p, s.a, s.b);
          const Vec2 r = p - c;
          const double n = r.norm();
          const Vec2 e_ab = (s.b - s.a).normalized();
          const Vec2 u = n > 0.0 ? Vec2(r / n) : Vec2(-e_ab.y(), e_ab.x());
          offer(n - s.radius, c + s.radius * u);
          break;
        }
        default: {
          Vec2 point;
          const double d = polygon_edge_distance(polygons_[i], p, point);
          offer(-d, point);
        }
      }
    });
  }
  if (best.signed_distance_m <= 0.0) return best;

  // Outside every obstacle: ring search. A cell at Chebyshev ring r >= 1 around (cx, cy) is at
  // least (r - 1) cells from q, and |p - x|^2 >= |p - q|^2 + |q - x|^2 for x in the rectangle.
  auto visit = [&](int x, int y) {
    if (x < 0 || y < 0 || x >= nx_ || y >= ny_) return;
    for_each_in_cell(x, y, [&](std::uint32_t e) {
      const std::uint32_t i = e & ~kKindMask;
      Vec2 c;
      double radius = 0.0;
      switch (e & kKindMask) {
        case kDisc:
          c = discs_[i].center;
          radius = discs_[i].radius;
          break;
        case kSegment:
          c = closest_on_segment(p, segments_[i].a, segments_[i].b);
          radius = segments_[i].radius;
          break;
        default:
          return;  // polygon areas matter only for containment
      }
      const Vec2 r = p - c;
      const double n = r.norm();
      if (n - radius < best.signed_distance_m)
        offer(n - radius, n > 0.0 ? Vec2(c + (radius / n) * r) : c);
    });
  };
  const double d_box2 = (p - q).squaredNorm();
  const int max_ring = std::max(nx_, ny_);
  visit(cx, cy);
  for (int ring = 1; ring <= max_ring; ++ring) {
    const double gap = (ring - 1) * cell_;
    if (d_box2 + gap * gap >= best.signed_distance_m * best.signed_distance_m) break;
    for (int x = cx - ring; x <= cx + ring; ++x) {
      visit(x, cy - ring);
      visit(x, cy + ring);
    }
    for (int y = cy - ring + 1; y <= cy + ring - 1; ++y) {
      visit(cx - ring, y);
      visit(cx + ring, y);
    }
  }
  return best;
}

double World::raycast(const Vec2& o, const Vec2& d, double max_range_m) const {
  if (!(max_range_m >= 0.0)) return kNoHit;
  if (contains(o)) return 0.0;
  double best = kNoHit;
  if (config_.bounds) {
    const Bounds& b = *config_.bounds;
    for (int a = 0; a < 2; ++a) {
      if (d[a] > 0.0) best = std::min(best, (b.max[a] - o[a]) / d[a]);
      if (d[a] < 0.0) best = std::min(best, (b.min[a] - o[a]) / d[a]);
    }
  }
  if (map_) best = std::min(best, map_->raycast(o, d, std::min(max_range_m, best)));
  if (nx_ > 0) {
    // Clip to the index rectangle, then walk its cells (Amanatides-Woo DDA).
    const double limit = std::min(max_range_m, best);
    const Vec2 hi = lo_ + Vec2(nx_ * cell_, ny_ * cell_);
    double t0 = 0.0, t1 = limit;
    bool miss = false;
    for (int a = 0; a < 2; ++a) {
      if (d[a] == 0.0) {
        miss = miss || o[a] < lo_[a] || o[a] > hi[a];
      } else {
        double ta = (lo_[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
      }
    }
    if (!miss && t0 <= t1) {
      const Vec2 s = o + t0 * d;
      int cell[2] = {cell_x(s.x()), cell_y(s.y())};
      const int n[2] = {nx_, ny_};
      int step[2];
      double next[2], delta[2];
      for (int a = 0; a < 2; ++a) {
        if (d[a] == 0.0) {
          step[a] = 0;
          next[a] = delta[a] = kNoHit;
        } else {
          step[a] = d[a] > 0.0 ? 1 : -1;
          const double boundary = lo_[a] + (cell[a] + (d[a] > 0.0 ? 1 : 0)) * cell_;
          next[a] = (boundary - o[a]) / d[a];
          delta[a] = cell_ / std::abs(d[a]);
        }
      }
      while (true) {
        for_each_in_cell(cell[0], cell[1], [&](std::uint32_t e) {
          const std::uint32_t i = e & ~kKindMask;
          switch (e & kKindMask) {
            case kDisc:
              best = std::min(best, ray_disc(o, d, discs_[i].center, discs_[i].radius));
              break;
            case kSegment: {
              const Segment& g = segments_[i];
              best = std::min(best, g.radius > 0.0 ? ray_capsule(o, d, g.a, g.b, g.radius)
                                                   : ray_segment(o, d, g.a, g.b));
              break;
            }
            default:
              break;
          }
        });
        const int a = next[0] < next[1] ? 0 : 1;
        const double exit = next[a];
        // Every primitive not yet tested lies beyond this cell's exit.
        if (best <= exit || exit > t1) break;
        cell[a] += step[a];
        if (cell[a] < 0 || cell[a] >= n[a]) break;
        next[a] += delta[a];
      }
    }
  }
  return best <= max_range_m ? best : kNoHit;
}

}  // namespace fleetform::world
