#pragma once
// One video frame of a run at simulated time t, drawn with cairo into an ARGB32 image: the world
// (grid, obstacles, landmarks), trails, the formation polygons, bodies with heading, the SLAM
// estimate, faults and the time, as replay.html draws them. Private to fleetform_plot.
//
// Everything that does not depend on t (colours, fault times, trail sampling, the groups) is
// prepared once in the constructor; draw() reuses its buffers (only the overlay's few strings
// are made per frame).
#include <cairo.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fleetform/plot/run_data.hpp"
#include "fleetform/plot/video.hpp"
#include "plot/video_world.hpp"

namespace fleetform::plot::detail {

/// A fault at t counts from t on (as in the replay), up to this rounding of the times.
inline constexpr double kEventEps_s = 1e-6;
/// A fault's label stays this long in the video (seconds of video, not of simulated time).
inline constexpr double kFaultLabelVideo_s = 3.0;

class FrameRenderer {
 public:
  /// @pre width_px, height_px > 0; the run has at least one log tick.
  FrameRenderer(const RunData& run, const VideoOptions& options);
  ~FrameRenderer();
  FrameRenderer(const FrameRenderer&) = delete;
  FrameRenderer& operator=(const FrameRenderer&) = delete;

  /// Draws the run at simulated time t_s (clamped to the run's time span).
  void draw(double t_s);

  /// The frame's pixels: height rows of stride() bytes, each pixel B, G, R, A in memory (cairo's
  /// native-endian ARGB32 on a little-endian machine, ffmpeg's "bgra").
  const unsigned char* pixels() const;
  int stride() const;
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct Pose {
    double x, y, theta, px, py;
    bool valid;
  };
  struct Group {
    int leader = -1;
    std::vector<int> followers;
  };
  struct Rgb {
    double r, g, b;
  };

  Pose pose_at(std::size_t robot) const;
  void locate(double t_s);
  bool present(std::size_t robot, double t_s) const;
  bool failed(std::size_t robot, double t_s) const;
  void draw_grid();
  void draw_world();
  void draw_trails(double t_s);
  void draw_polygons(double t_s);
  void draw_beams(double t_s);
  void draw_bodies(double t_s);
  void draw_slam(double t_s);
  void draw_overlay(double t_s);  // video_overlay.cpp
  void draw_legend();             // video_overlay.cpp
  void set_rgb(const Rgb& c, double alpha = 1.0);
  void text(double x, double y, const std::string& s, double size_px, bool bold);

  const RunData& run_;
  int width_, height_;
  double ui_;  // pixel scale of lines and text: 1 at 720 px high
  VideoView view_;
  double trail_s_;
  double label_s_;  // how long a fault label stays (simulated seconds: 3 s of video)
  double speed_;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;

  std::vector<Rgb> colors_;  // per robot
  std::vector<double> stop_t_, remove_t_, join_t_;
  std::vector<Group> groups_;              // by fleet.csv group number
  std::vector<std::size_t> trail_ticks_;   // the ticks trails pass through (a fixed stride)
  std::vector<std::string> fault_labels_;  // per events.csv row (faults only)

  // Per frame: the tick at or before t and the interpolation weight towards the next one.
  std::size_t tick_ = 0;
  double alpha_ = 0.0;
  std::vector<Pose> poses_;                         // per robot, reused every frame
  std::vector<std::pair<double, double>> polygon_;  // reused
  VideoWorld world_;                                // polygons, walls, map cells, beams
  std::vector<Vec3> beam_poses_;                    // per robot, reused (NaN x: not drawn)
};

}  // namespace fleetform::plot::detail
