#include "fleetform/formation/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fleetform::formation {

FormationSample FormationMeasure::measure(std::span<const Vec2> follower_points,
                                          const Vec2& centre) {
  FormationSample s;
  const std::size_t n = follower_points.size();
  if (n == 0) return s;
  double sum_sq = 0.0;
  for (const Vec2& p : follower_points) {
    const double e = std::abs((p - centre).norm() - target_radius_m);
    sum_sq += e * e;
    s.radius_error_max_m = std::max(s.radius_error_max_m, e);
  }
  s.radius_error_rms_m = std::sqrt(sum_sq / static_cast<double>(n));
  if (n == 2) {
    s.spacing_error_max_m = std::abs((follower_points[0] - follower_points[1]).norm() - spacing_m);
  } else if (n >= 3) {
    // Angular neighbours around the centre (docs/design.md §4.7): sort by angle, O(n log n).
    by_angle_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 d = follower_points[i] - centre;
      by_angle_[i] = {std::atan2(d.y(), d.x()), static_cast<int>(i)};
    }
    std::sort(by_angle_.begin(), by_angle_.end());
    for (std::size_t k = 0; k < n; ++k) {
      const Vec2& a = follower_points[static_cast<std::size_t>(by_angle_[k].second)];
      const Vec2& b = follower_points[static_cast<std::size_t>(by_angle_[(k + 1) % n].second)];
      s.spacing_error_max_m = std::max(s.spacing_error_max_m, std::abs((a - b).norm() - spacing_m));
    }
  }
  s.in_formation = s.radius_error_max_m < tolerance_fraction * target_radius_m &&
                   (n < 2 || s.spacing_error_max_m < tolerance_fraction * spacing_m);
  return s;
}

void FormationTracker::set_target_radius(double target_radius_m) {
  measure_.target_radius_m = target_radius_m;
  streak_start_s_ = std::numeric_limits<double>::quiet_NaN();
  sum_sq_streak_ = 0.0;
  count_streak_ = 0;
}

void FormationTracker::set_polygon(double target_radius_m, double spacing_m) {
  measure_.spacing_m = spacing_m;
  set_target_radius(target_radius_m);
}

FormationTracker::FormationTracker(double target_radius_m, double spacing_m,
                                   double tolerance_fraction) {
  measure_.target_radius_m = target_radius_m;
  measure_.spacing_m = spacing_m;
  measure_.tolerance_fraction = tolerance_fraction;
}

FormationSample FormationTracker::add(double t_s, std::span<const Vec2> follower_points,
                                      const Vec2& centre) {
  last_ = measure_.measure(follower_points, centre);
  ++ticks_;
  const double n = static_cast<double>(follower_points.size());
  const double sum_sq = last_.radius_error_rms_m * last_.radius_error_rms_m * n;
  sum_sq_all_ += sum_sq;
  count_all_ += follower_points.size();
  if (last_.in_formation) {
    if (std::isnan(streak_start_s_)) {
      streak_start_s_ = t_s;
      sum_sq_streak_ = 0.0;
      count_streak_ = 0;
    }
    sum_sq_streak_ += sum_sq;
    count_streak_ += follower_points.size();
  } else {
    streak_start_s_ = std::numeric_limits<double>::quiet_NaN();
  }
  return last_;
}

double FormationTracker::time_to_formation_s() const {
  return streak_start_s_;
}

double FormationTracker::radius_error_rms_m() const {
  if (!std::isnan(streak_start_s_) && count_streak_ > 0) {
    return std::sqrt(sum_sq_streak_ / static_cast<double>(count_streak_));
  }
  return radius_error_rms_whole_run_m();
}

double FormationTracker::radius_error_rms_whole_run_m() const {
  return count_all_ == 0 ? 0.0 : std::sqrt(sum_sq_all_ / static_cast<double>(count_all_));
}

ContactMonitor::ContactMonitor(std::size_t robots, double max_body_radius_m)
    : max_body_radius_m_(std::max(max_body_radius_m, 0.0)),
      grid_(max_body_radius_m > 0.0 ? 2.0 * max_body_radius_m : 1.0) {
  grid_.reserve(robots);
  overlapping_.reserve(robots);
  prev_overlapping_.reserve(robots);
  by_x_.reserve(robots);
  const std::size_t chunks = (robots + kChunkRobots - 1) / kChunkRobots;
  chunk_best2_.reserve(chunks);
  chunk_overlaps_.reserve(chunks);
}

double ContactMonitor::scan(std::span<const Vec2> axles, std::span<const double> radii,
                            std::size_t begin, std::size_t end, bool collect, bool& any_overlap) {
  const double reach = grid_.cell_size_m();
  double best2 = std::numeric_limits<double>::infinity();
  for (std::size_t i = begin; i < end; ++i) {
    const double ri = radii[i];
    if (ri <= 0.0) continue;
    const int id = static_cast<int>(i);
    grid_.for_each_within(axles[i], reach, [&](int j, const Vec2& aj) {
      const double rj = radii[static_cast<std::size_t>(j)];
      if (j <= id || rj <= 0.0) return;
      const double d2 = (aj - axles[i]).squaredNorm();
      best2 = std::min(best2, d2);
      if (d2 < (ri + rj) * (ri + rj)) {
        any_overlap = true;
        if (collect) overlapping_.emplace_back(id, j);
      }
    });
  }
  return best2;
}

ContactMonitor::Tick ContactMonitor::add(std::span<const Vec2> axles,
                                         std::span<const double> body_radii_m,
                                         const RangeRunner* runner) {
  Tick tick;
  const std::size_t n = axles.size();
  if (body_radii_m.size() != n) {  // checked in every build type: a size comparison per tick
    throw std::invalid_argument("ContactMonitor::add: body_radii_m has " +
                                std::to_string(body_radii_m.size()) + " elements but axles has " +
                                std::to_string(n) + " (they must match)");
  }
  grid_.build(axles);
  std::swap(prev_overlapping_, overlapping_);
  overlapping_.clear();
  // Every pair closer than the cell size c = 2 r_max is found by the grid, so if any exists the
  // minimum over those is the global minimum; overlaps (distance < r_i + r_j <= c) are among them.
  // The search runs in fixed chunks of robots, each with its own minimum (a minimum does not
  // depend on the order it is taken in); the overlapping pairs, rare, are collected afterwards
  // chunk by chunk in robot order, so the list is the serial search's whatever ran the chunks.
  const std::size_t chunks = (n + kChunkRobots - 1) / kChunkRobots;
  chunk_best2_.resize(chunks);
  chunk_overlaps_.resize(chunks);
  for_ranges(runner, chunks, 1, [&](std::size_t first, std::size_t last) {
    for (std::size_t c = first; c < last; ++c) {
      bool any = false;
      chunk_best2_[c] = scan(axles, body_radii_m, c * kChunkRobots,
                             std::min(n, (c + 1) * kChunkRobots), false, any);
      chunk_overlaps_[c] = any ? 1 : 0;
    }
  });
  double best2 = std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < chunks; ++c) {
    best2 = std::min(best2, chunk_best2_[c]);
    if (chunk_overlaps_[c] == 0) continue;
    bool any = false;
    scan(axles, body_radii_m, c * kChunkRobots, std::min(n, (c + 1) * kChunkRobots), true, any);
  }
  if (std::isinf(best2)) {
    // All bodies farther apart than c: exact closest pair by an x-sorted sweep (only pairs whose
    // x gap is below the best distance so far are examined).
    by_x_.clear();
    for (std::size_t i = 0; i < n; ++i) {
      if (body_radii_m[i] > 0.0 && axles[i].allFinite()) {
        by_x_.emplace_back(axles[i].x(), static_cast<int>(i));
      }
    }
    std::sort(by_x_.begin(), by_x_.end());
    for (std::size_t a = 0; a < by_x_.size(); ++a) {
      for (std::size_t b = a + 1; b < by_x_.size(); ++b) {
        const double dx = by_x_[b].first - by_x_[a].first;
        if (dx * dx >= best2) break;
        best2 = std::min(best2, (axles[static_cast<std::size_t>(by_x_[b].second)] -
                                 axles[static_cast<std::size_t>(by_x_[a].second)])
                                    .squaredNorm());
      }
    }
  }
  tick.min_distance_m = std::sqrt(best2);
  std::sort(overlapping_.begin(), overlapping_.end());
  tick.overlapping_pairs = static_cast<int>(overlapping_.size());
  // New contacts: pairs in overlapping_ not in prev_overlapping_ (both sorted).
  std::size_t p = 0;
  for (const auto& pair : overlapping_) {
    while (p < prev_overlapping_.size() && prev_overlapping_[p] < pair) ++p;
    if (p == prev_overlapping_.size() || prev_overlapping_[p] != pair) ++tick.new_contacts;
  }
  collisions_ += tick.new_contacts;
  min_distance_m_ = std::min(min_distance_m_, tick.min_distance_m);
  last_ = tick;
  return tick;
}

}  // namespace fleetform::formation
