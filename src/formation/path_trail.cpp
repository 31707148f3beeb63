#include "fleetform/formation/path_trail.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace fleetform::formation {

PathTrail::PathTrail(double length_m, double step_m) : step_m_(step_m) {
  if (!(std::isfinite(step_m) && step_m > 0.0) || !(std::isfinite(length_m) && length_m >= 0.0)) {
    throw std::invalid_argument("PathTrail: step_m must be > 0 and length_m >= 0 (finite), got " +
                                std::to_string(step_m) + " and " + std::to_string(length_m));
  }
  // Stored points are at least step_m apart along the path, so length / step + 2 of them span
  // length_m behind the newest (one more for the segment from the newest to the leader).
  const auto n = static_cast<std::size_t>(std::ceil(length_m / step_m)) + 2;
  points_.resize(n);
  arc_m_.resize(n);
}

void PathTrail::add(const Vec2& p) {
  if (points_.empty()) return;
  if (count_ == 0) {
    head_ = 0;
    points_[0] = p;
    arc_m_[0] = 0.0;
    count_ = 1;
    return;
  }
  const double d = (p - points_[head_]).norm();
  if (d < step_m_) return;
  const double arc = arc_m_[head_] + d;
  head_ = (head_ + 1) % points_.size();
  points_[head_] = p;
  arc_m_[head_] = arc;
  if (count_ < points_.size()) ++count_;
}

void PathTrail::points_behind(const Vec2& p, double spacing_m, std::span<Vec2> out) const {
  if (count_ == 0) {
    for (Vec2& o : out) o = p;
    return;
  }
  // Walk back from the leader: segment [older, newer] covers arc lengths [a_older, a_newer] of
  // the path; the targets a_now - (k + 1) spacing decrease with k, so one walk serves them all.
  const std::size_t n = points_.size();
  Vec2 newer = p;
  double a_newer = arc_m_[head_] + (p - points_[head_]).norm();
  const double a_now = a_newer;
  std::size_t older = head_, left = count_;  // stored points not passed yet, `older` the next
  bool older_is_stored = true;
  for (std::size_t k = 0; k < out.size(); ++k) {
    const double target = a_now - static_cast<double>(k + 1) * spacing_m;
    while (older_is_stored && arc_m_[older] > target) {
      newer = points_[older];
      a_newer = arc_m_[older];
      if (--left == 0) {
        older_is_stored = false;
        break;
      }
      older = (older + n - 1) % n;
    }
    if (!older_is_stored) {
      out[k] = newer;  // the path is shorter than the target: its oldest point
      continue;
    }
    const double span = a_newer - arc_m_[older];
    const double t = span > 0.0 ? (a_newer - target) / span : 0.0;
    out[k] = newer + t * (points_[older] - newer);
  }
}

}  // namespace fleetform::formation
