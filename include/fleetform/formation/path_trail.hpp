#pragma once
// The driven path of a leader as a ring buffer of its past positions, for the column mode of
// `formation.adapt`: the followers fall in line on it at fixed arc lengths behind the leader.
#include <cstddef>
#include <span>
#include <vector>

#include "fleetform/common/types.hpp"

namespace fleetform::formation {

class PathTrail {
 public:
  /// Keeps at least `length_m` of path behind the newest point, sampled every `step_m` (a point
  /// is stored when the leader is step_m from the last stored one). Allocates once, here.
  /// @throws std::invalid_argument unless step_m > 0 and length_m >= 0 (both finite).
  PathTrail(double length_m, double step_m);
  PathTrail() = default;

  /// The leader is at p now: stored when it is step_m or more from the last stored point (or
  /// nothing is stored yet). Never allocates.
  void add(const Vec2& p);
  /// out[k] = the point of the path (stored points joined by straight segments, and the last
  /// one joined to p) at arc length (k + 1) * spacing_m behind p; the oldest stored point when
  /// the path is shorter than that; p itself when nothing is stored. Never allocates.
  /// @pre spacing_m >= 0.
  void points_behind(const Vec2& p, double spacing_m, std::span<Vec2> out) const;
  std::size_t size() const { return count_; }

 private:
  std::vector<Vec2> points_;   // ring: newest at head_, count_ of them
  std::vector<double> arc_m_;  // arc length of each stored point from the first one ever stored
  std::size_t head_ = 0, count_ = 0;
  double step_m_ = 0.0;
};

}  // namespace fleetform::formation
