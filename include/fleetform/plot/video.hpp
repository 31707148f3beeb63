#pragma once
// Videos of a run folder: an MP4 (H.264) or a GIF of the run as the replay draws it (world,
// trails, bodies with heading, formation polygons, the SLAM estimate, faults, the time).
//
// Frames are drawn with cairo and piped as raw BGRA images to the `ffmpeg` program, which
// encodes them (docs/outputs.md, "Videos"). The video is written under a temporary name next to
// the final one and renamed only once ffmpeg has finished it, so a failed or interrupted encoding
// never leaves a partial file under the final name.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "fleetform/common/named_enum.hpp"
#include "fleetform/plot/run_data.hpp"

namespace fleetform::plot {

/// The container and codec of a video.
enum class VideoFormat {
  mp4,  // H.264 (libx264), yuv420p, MP4 container
  gif,  // GIF, one 256-colour palette for the whole video (ffmpeg palettegen / paletteuse)
};

struct VideoOptions {
  VideoFormat format = VideoFormat::mp4;
  int fps = 30;        // video frames per second
  double speed = 1.0;  // simulated seconds per video second (10: a long run at 10x)
  int width_px = 1280;
  int height_px = 720;
  /// Trails show the last trail_s of simulated time (infinity: the whole path so far).
  double trail_s = 20.0;
  /// The program that encodes (looked up on PATH unless it contains a '/').
  std::string ffmpeg = "ffmpeg";
  /// Called after each frame with (frames done, frames in all); may be empty.
  std::function<void(std::size_t, std::size_t)> on_frame;
  /// When set and true, encoding stops at the next frame: write_video throws VideoInterrupted
  /// and leaves no file.
  const std::atomic<bool>* stop = nullptr;

  /// @throws std::invalid_argument naming the option: fps in [1, 240]; speed finite and > 0;
  /// width and height even and in [64, 7680]; trail_s > 0 (infinity allowed).
  void validate() const;
};

/// The encoder cannot be run: ffmpeg is not installed (or not executable), or lacks the encoder.
struct VideoEncoderUnavailable : std::runtime_error {
  using std::runtime_error::runtime_error;
};
/// ffmpeg failed while encoding or could not write the file (its message is included).
struct VideoEncodingFailed : std::runtime_error {
  using std::runtime_error::runtime_error;
};
/// VideoOptions::stop was raised before the video was complete.
struct VideoInterrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The most frames a video may have (about 9 h at 30 fps): more is a mistake in fps or speed
/// (e.g. --speed 1e-6), not a video anyone waits for.
inline constexpr std::size_t kMaxVideoFrames = 1'000'000;

/// Frames of a run of `duration_s` simulated seconds: one at t0 and one every speed / fps
/// seconds up to the end, floor(duration_s * fps / speed) + 1 (computed in double, so that no
/// speed overflows it).
/// @pre options valid, duration_s >= 0 (finite) and at most kMaxVideoFrames frames.
/// @throws std::invalid_argument otherwise.
std::size_t video_frame_count(double duration_s, const VideoOptions& options);

/// Refuses a video file name that exists and is not a regular file (a device, fifo, folder, or a
/// link to one): the video is renamed onto its name at the end, which would replace it.
/// @throws std::invalid_argument naming the file.
void check_video_target(const std::filesystem::path& path);

/// Writes the video of `run` to `path` (format options.format, whatever the file's extension).
/// @pre options.validate() passes; the run has at least one log tick.
/// @throws std::invalid_argument (bad options, empty run, too many frames, `path` not a regular
/// file: check_video_target), VideoEncoderUnavailable,
/// VideoEncodingFailed, VideoInterrupted, std::filesystem::filesystem_error (the rename).
void write_video(const RunData& run, const std::filesystem::path& path,
                 const VideoOptions& options = {});
/// Same, reading the run folder first (load_run).
void write_video(const std::filesystem::path& run_dir, const std::filesystem::path& path,
                 const VideoOptions& options = {});

/// Where a video of width_px x height_px puts the world: the map window (compute_map_window)
/// fitted with equal aspect and centred, pixel (u, v) = (x0_px + scale * x, y0_px - scale * y),
/// v growing downwards from the top row.
struct VideoView {
  double scale_px_per_m = 1.0, x0_px = 0.0, y0_px = 0.0;
  double u(double x_m) const { return x0_px + scale_px_per_m * x_m; }
  double v(double y_m) const { return y0_px - scale_px_per_m * y_m; }
};
VideoView video_view(const RunData& run, int width_px, int height_px);

/// A robot's body colour in videos (sRGB, the colour replay.html gives it): one palette colour
/// per robot, by group for fleets of more than 20; black for a virtual leader.
/// @pre robot < run.fleet.size(). @throws std::out_of_range otherwise.
std::array<std::uint8_t, 3> video_robot_rgb(const RunData& run, std::size_t robot);

/// run_dir/video.mp4 or run_dir/video.gif.
std::filesystem::path default_video_path(const std::filesystem::path& run_dir, VideoFormat format);

}  // namespace fleetform::plot

namespace fleetform {
template <>
struct EnumNames<plot::VideoFormat> {
  static constexpr std::array<std::pair<plot::VideoFormat, std::string_view>, 2> values{
      {{plot::VideoFormat::mp4, "mp4"}, {plot::VideoFormat::gif, "gif"}}};
};
}  // namespace fleetform
