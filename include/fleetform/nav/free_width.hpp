#pragma once
// How wide the free space around a robot is, across its heading (docs/navigation.md): from one
// scan, the nearest obstacle point on the left and on the right within a strip along the heading.
// A formation narrower than this fits through; a wider one shrinks or falls into a column.
#include <span>

namespace fleetform::nav {

struct FreeWidth {
  double left_m = 0.0;   // nearest point's lateral distance on the left (y > 0), or max range
  double right_m = 0.0;  // on the right (y < 0), or max range
  double width_m = 0.0;  // left + right
};

/// In the robot frame (x along the heading, y to the left), scan point k is
/// ranges[k] (cos angles[k], sin angles[k]); readings >= max_range_m (nothing hit), not finite or
/// < 0 are not points. Only points with -behind_m <= x <= ahead_m count: left_m is the least y of
/// those with y > 0, right_m the least -y of those with y < 0 (points exactly on the heading line,
/// y == 0, block both sides: width 0). A side without a point reads max_range_m (the scan sees no
/// further). O(beams), no allocation.
/// @pre angles.size() == ranges.size(), max_range_m > 0, ahead_m, behind_m >= 0 (all finite).
/// @throws std::invalid_argument otherwise.
FreeWidth free_width(std::span<const double> angles, std::span<const double> ranges,
                     double max_range_m, double ahead_m = 1.0, double behind_m = 0.0);

}  // namespace fleetform::nav
