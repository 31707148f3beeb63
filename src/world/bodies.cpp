#include "fleetform/world/bodies.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "world/fan_kernels.hpp"

namespace fleetform::world {

namespace {
std::size_t bucket_count_for(std::size_t bodies) {
  std::size_t n = 16;
  while (n < 2 * bodies) n *= 2;
  return n;
}
}  // namespace

BodyIndex::BodyIndex(double cell_size_m) {
  cell_ = cell_size_m > 0.0 && std::isfinite(cell_size_m) ? cell_size_m : 1.0;
  inv_cell_ = 1.0 / cell_;
}

void BodyIndex::reserve(std::size_t bodies) {
  centers_.reserve(bodies);
  radii_.reserve(bodies);
  bucket_start_.reserve(bucket_count_for(bodies) + 1);
  entries_.reserve(4 * bodies);
  pair_bucket_.reserve(4 * bodies);
  pair_body_.reserve(4 * bodies);
}

std::size_t BodyIndex::bucket(std::int64_t x, std::int64_t y) const {
  // Two large odd multipliers mix the cell coordinates (as the neighbour grid does).
  const std::uint64_t h = static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ull ^
                          static_cast<std::uint64_t>(y) * 0xC2B2AE3D27D4EB4Full;
  return static_cast<std::size_t>(h ^ (h >> 29)) & mask_;
}

void BodyIndex::build(std::span<const Vec2> centers, std::span<const double> radii) {
  if (centers.size() != radii.size()) {
    throw std::invalid_argument("BodyIndex::build: centers and radii differ in size");
  }
  for (std::size_t i = 0; i < centers.size(); ++i) {
    if (!centers[i].allFinite() || !(radii[i] >= 0.0) || !std::isfinite(radii[i])) {
      throw std::invalid_argument("BodyIndex::build: body " + std::to_string(i) +
                                  " has a non-finite centre or a negative radius");
    }
  }
  centers_.assign(centers.begin(), centers.end());
  radii_.assign(radii.begin(), radii.end());
  const std::size_t buckets = bucket_count_for(centers.size());
  mask_ = buckets - 1;
  pair_bucket_.clear();
  pair_body_.clear();
  for (std::size_t i = 0; i < centers.size(); ++i) {
    const std::int64_t x0 = coord(centers[i].x() - radii[i]), x1 = coord(centers[i].x() + radii[i]);
    const std::int64_t y0 = coord(centers[i].y() - radii[i]), y1 = coord(centers[i].y() + radii[i]);
    for (std::int64_t y = y0; y <= y1; ++y) {
      for (std::int64_t x = x0; x <= x1; ++x) {
        pair_bucket_.push_back(static_cast<std::uint32_t>(bucket(x, y)));
        pair_body_.push_back(static_cast<std::uint32_t>(i));
      }
    }
  }
  bucket_start_.assign(buckets + 1, 0u);
  for (std::uint32_t b : pair_bucket_) ++bucket_start_[b + 1];
  for (std::size_t b = 0; b < buckets; ++b) bucket_start_[b + 1] += bucket_start_[b];
  entries_.resize(pair_body_.size());
  for (std::size_t k = 0; k < pair_body_.size(); ++k)
    entries_[bucket_start_[pair_bucket_[k]]++] = pair_body_[k];
  for (std::size_t b = buckets; b > 0; --b) bucket_start_[b] = bucket_start_[b - 1];
  bucket_start_[0] = 0;
}

double BodyIndex::raycast(const Vec2& o, const Vec2& d, double max_range_m, int exclude) const {
  if (centers_.empty() || !(max_range_m >= 0.0)) return kNoHit;
  double best = kNoHit;
  std::int64_t cell[2] = {coord(o.x()), coord(o.y())};
  std::int64_t step[2];
  double next[2], delta[2];
  for (int a = 0; a < 2; ++a) {
    if (d[a] == 0.0) {
      step[a] = 0;
      next[a] = delta[a] = kNoHit;
    } else {
      step[a] = d[a] > 0.0 ? 1 : -1;
      const double boundary = static_cast<double>(cell[a] + (d[a] > 0.0 ? 1 : 0)) * cell_;
      next[a] = (boundary - o[a]) / d[a];
      delta[a] = cell_ / std::abs(d[a]);
    }
  }
  while (true) {
    const std::size_t b = bucket(cell[0], cell[1]);
    for (std::uint32_t k = bucket_start_[b]; k < bucket_start_[b + 1]; ++k) {
      const std::uint32_t i = entries_[k];
      if (static_cast<int>(i) == exclude) continue;
      best = std::min(best, ray_disc(o, d, centers_[i], radii_[i]));
    }
    const int a = next[0] < next[1] ? 0 : 1;
    const double exit = next[a];
    if (best <= exit || exit > max_range_m) break;
    cell[a] += step[a];
    next[a] += delta[a];
  }
  return best <= max_range_m ? best : kNoHit;
}

void BodyIndex::raycast_fan(const RayFan& fan, std::span<const Vec2> directions, int exclude,
                            FanScratch& scratch, std::span<double> out) const {
  raycast_fan(fan, directions, exclude, scratch, out, simd_level());
}

void BodyIndex::raycast_fan(const RayFan& fan, std::span<const Vec2> directions, int exclude,
                            FanScratch& scratch, std::span<double> out, SimdLevel level) const {
  const std::size_t beams = static_cast<std::size_t>(std::max(fan.beams, 0));
  if (directions.size() != beams || out.size() != beams || !(fan.increment_rad > 0.0)) {
    throw std::invalid_argument(
        "BodyIndex::raycast_fan: directions and out must hold one value per beam");
  }
  if (level != SimdLevel::scalar && !simd_supported(level)) {
    throw std::invalid_argument("BodyIndex::raycast_fan: this CPU lacks SIMD level " +
                                std::string(to_string(level)));
  }
  if (centers_.empty() || !(fan.max_range_m >= 0.0)) return;
  const Vec2& o = fan.origin;
  const double range = fan.max_range_m;
  const std::uint32_t epoch = scratch.next_epoch(centers_.size());
  const std::int64_t x0 = coord(o.x() - range), x1 = coord(o.x() + range);
  const std::int64_t y0 = coord(o.y() - range), y1 = coord(o.y() + range);
  // The vectorised arcs take the candidates as structure of arrays, written as they are found.
  const bool vectorised = level != SimdLevel::scalar;
  FanCandidates& dc = scratch.discs;
  dc.ensure(centers_.size());
  dc.clear();
  auto gather = [&](std::size_t b) {
    for (std::uint32_t k = bucket_start_[b]; k < bucket_start_[b + 1]; ++k) {
      const std::uint32_t i = entries_[k];
      if (static_cast<int>(i) == exclude || scratch.stamp[i] == epoch) continue;
      scratch.stamp[i] = epoch;
      if (vectorised) {
        dc.push(i, centers_[i], centers_[i], radii_[i]);
      } else {
        scratch.candidates.push_back(i);
      }
    }
  };
  // A range wider than the table: every bucket once instead of every cell of the square.
  const double cells = static_cast<double>(x1 - x0 + 1) * static_cast<double>(y1 - y0 + 1);
  if (cells > static_cast<double>(mask_ + 1)) {
    for (std::size_t b = 0; b <= mask_; ++b) gather(b);
  } else {
    // Only the cells that reach into the range's circle (a body within range overlaps one).
    const double reach2 = range * range * (1.0 + 1e-9);
    for (std::int64_t y = y0; y <= y1; ++y) {
      const double cy = static_cast<double>(y) * cell_;
      const double dy = std::max({0.0, cy - o.y(), o.y() - (cy + cell_)});
      for (std::int64_t x = x0; x <= x1; ++x) {
        const double cx = static_cast<double>(x) * cell_;
        const double dx = std::max({0.0, cx - o.x(), o.x() - (cx + cell_)});
        if (dx * dx + dy * dy <= reach2) gather(bucket(x, y));
      }
    }
  }
  if (vectorised) {
    // The bodies' beams from the vectorised arcs (fan_kernels.hpp), then the same exact tests.
    detail::disc_beams(level, detail::make_frame(fan), dc);
    for (std::size_t n = 0; n < dc.size; ++n) {
      if (dc.last[n] < dc.first[n] && dc.wrap_end[n] < 0.0) continue;  // no beam: most of them
      const double near = dc.near_m[n];
      const std::uint32_t i = dc.code[n];
      const DiscRays rays(o, centers_[i], radii_[i]);
      for_each_candidate_beam(dc, n, [&](int k) {
        if (out[k] <= near) return;
        const double t = rays.hit(directions[k]);
        if (t <= range) out[k] = std::min(out[k], t);
      });
    }
    return;
  }
  for (const std::uint32_t i : scratch.candidates) {
    BeamArc arc;
    if (!disc_arc(o, centers_[i], radii_[i], range, arc)) continue;
    const DiscRays rays(o, centers_[i], radii_[i]);  // ray_disc's terms, the same bits
    for_each_beam_in_arc(fan, arc.start_rad, arc.width_rad, [&](int k) {
      if (out[k] <= arc.near_m) return;  // nearer than the whole body already: nothing to change
      const double t = rays.hit(directions[k]);
      if (t <= range) out[k] = std::min(out[k], t);
    });
  }
}

}  // namespace fleetform::world
