#include "fleetform/nav/free_width.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fleetform::nav {

FreeWidth free_width(std::span<const double> angles, std::span<const double> ranges,
                     double max_range_m, double ahead_m, double behind_m) {
  if (angles.size() != ranges.size())
    throw std::invalid_argument("free_width: angles and ranges differ in size");
  if (!std::isfinite(max_range_m) || !(max_range_m > 0.0))
    throw std::invalid_argument("free_width: max_range_m must be > 0 and finite");
  if (!std::isfinite(ahead_m) || !std::isfinite(behind_m) || ahead_m < 0.0 || behind_m < 0.0)
    throw std::invalid_argument("free_width: ahead_m and behind_m must be >= 0 and finite");
  FreeWidth out{max_range_m, max_range_m, 0.0};
  for (std::size_t k = 0; k < ranges.size(); ++k) {
    const double r = ranges[k];
    if (!std::isfinite(r) || r < 0.0 || r >= max_range_m) continue;
    const double x = r * std::cos(angles[k]), y = r * std::sin(angles[k]);
    if (x < -behind_m || x > ahead_m) continue;
    if (y >= 0.0) out.left_m = std::min(out.left_m, y);
    if (y <= 0.0) out.right_m = std::min(out.right_m, -y);
  }
  out.width_m = out.left_m + out.right_m;
  return out;
}

}  // namespace fleetform::nav
