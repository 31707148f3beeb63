#pragma once
// Fixed-size Eigen aliases used across fleetform for the 2x2 and 3x3 algebra (docs/design.md
// §1.3).
#include <Eigen/Dense>

namespace fleetform {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat2 = Eigen::Matrix2d;
using Mat3 = Eigen::Matrix3d;

inline constexpr double kPi = 3.14159265358979323846;

/// A disc in the world that robots must not enter: the one obstacle type of the library (scenario,
/// formation fields, metrics and figures).
struct CircleObstacle {
  Vec2 center = Vec2::Zero();  // m
  double radius_m = 0.5;       // m, > 0
};

/// Wraps an angle (rad) to (-pi, pi]. Non-finite input gives NaN; never throws.
double wrap_angle(double angle_rad);

}  // namespace fleetform
