#pragma once
// The video's world beyond the discs (video_world.cpp): polygons, walls, the occupied cells of an
// occupancy map and the lidar beams. The geometry is converted once (VideoWorld's constructor);
// every frame only strokes and fills it.
#include <cairo.h>

#include <cstddef>
#include <cstdint>
#include <vector>

#include "fleetform/plot/run_data.hpp"
#include "fleetform/plot/video.hpp"

namespace fleetform::plot::detail {

class VideoWorld {
 public:
  explicit VideoWorld(const RunData& run);

  /// Fills the polygons, walls and map cells (world metres through `view`).
  void draw_geometry(cairo_t* cr, const VideoView& view, double ui) const;

  /// The beams of every robot with scans, from `poses[robot]` (x, y, theta; NaN x: not drawn),
  /// of each robot's latest scan at or before t_s.
  void draw_beams(cairo_t* cr, const VideoView& view, double ui, double t_s,
                  const std::vector<Vec3>& poses) const;

  bool has_scans() const { return !scans_.empty(); }

 private:
  struct Scan {  // one robot's scan: the rows [first, first + beams) of scans.csv
    double t_s;
    int robot;
    std::size_t first, beams;
  };
  const RunData& run_;
  std::vector<Vec2> map_quads_;             // 4 corners per occupied run of the map
  std::vector<Scan> scans_;                 // in time order
  mutable std::vector<std::uint8_t> seen_;  // per robot, reused by draw_beams
};

}  // namespace fleetform::plot::detail
