#pragma once
// A cheap atan2 for culling obstacles by angle in a ray fan (ray_fan.hpp): the fan only needs an
// arc that contains every direction meeting an obstacle, so an angle that is off by a known bound
// and an arc widened by more than that bound are as good as the exact ones (each beam in the arc
// is then decided by the exact ray test). std::atan2 and std::asin were a third of a lidar
// scan's time.
#include <algorithm>
#include <cmath>

#include "fleetform/common/types.hpp"

namespace fleetform::world {

/// Bound on |fast_atan2(y, x) - std::atan2(y, x)| (rad) for finite arguments; the polynomial
/// alone is within 3.8e-8 (tested densely against std::atan2).
inline constexpr double kFastAtan2MaxError_rad = 1e-7;

/// atan2(y, x) in [-pi, pi] to within kFastAtan2MaxError_rad; 0 for (0, 0). The octant's ratio
/// t = min(|x|, |y|) / max(|x|, |y|) in [0, 1] goes through an odd polynomial of degree 15
/// fitted to atan on [0, 1] (weighted least squares towards the minimax error), then the octant's
/// symmetries: atan(1/t) = pi/2 - atan(t), the left half plane pi - a, the lower one -a.
inline double fast_atan2(double y, double x) {
  // Written with min/max, selects and copysign so that the compiler can keep it free of branches:
  // the octant of an obstacle seen from a lidar is random, and mispredicted branches cost more
  // than the polynomial.
  const double ax = std::abs(x), ay = std::abs(y);
  const double hi = std::max(ax, ay), lo = std::min(ax, ay);
  const double t = hi > 0.0 ? lo / hi : 0.0, z = t * t;
  double a = -0.004054564369805516;
  a = a * z + 0.021862954682443106;
  a = a * z - 0.05591233603683468;
  a = a * z + 0.09642199428563607;
  a = a * z - 0.139086311830167;
  a = a * z + 0.19946566230450888;
  a = a * z - 0.33329860873496403;
  a = a * z + 0.9999993356214708;
  a *= t;
  a = ay > ax ? 0.5 * kPi - a : a;
  a = x < 0.0 ? kPi - a : a;
  return std::copysign(a, y);
}

}  // namespace fleetform::world
