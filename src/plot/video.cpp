// write_video: the frames of a run (FrameRenderer) piped to ffmpeg (FfmpegProcess), written under a
// temporary name next to the final file and renamed only when ffmpeg has finished it.
#include "fleetform/plot/video.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "plot/video_encoder.hpp"
#include "plot/video_frames.hpp"

namespace fleetform::plot {

namespace fs = std::filesystem;

namespace {

constexpr int kMinSidePx = 64, kMaxSidePx = 7680;
/// Frames the GIF palette is computed from (evenly spread over the video): the colours of a
/// frame are the fixed colours of the drawing, so a sample finds them all.
constexpr std::size_t kPaletteFrames = 24;

/// Removes the files it holds unless released (a failed or interrupted video leaves nothing).
class TempFiles {
 public:
  explicit TempFiles(std::vector<fs::path> files) : files_(std::move(files)) {}
  ~TempFiles() {
    for (const fs::path& f : files_) {
      std::error_code ec;
      fs::remove(f, ec);
    }
  }
  TempFiles(const TempFiles&) = delete;
  TempFiles& operator=(const TempFiles&) = delete;

 private:
  std::vector<fs::path> files_;
};

/// ffmpeg's arguments for raw BGRA frames of the options' size and rate on its input.
std::vector<std::string> raw_input_args(const VideoOptions& o) {
  return {"-hide_banner", "-nostdin",
          "-loglevel",    "error",
          "-f",           "rawvideo",
          "-pix_fmt",     "bgra",
          "-video_size",  fmt::format("{}x{}", o.width_px, o.height_px),
          "-framerate",   std::to_string(o.fps),
          "-i",           "-"};
}

std::vector<std::string> mp4_args(const VideoOptions& o, const fs::path& out) {
  std::vector<std::string> a = raw_input_args(o);
  // yuv420p (and so an even size) is what players and browsers decode; faststart puts the index
  // first so that the file plays while it downloads.
  for (const char* s : {"-c:v", "libx264", "-preset", "veryfast", "-crf", "20", "-pix_fmt",
                        "yuv420p", "-movflags", "+faststart", "-f", "mp4", "-y"})
    a.emplace_back(s);
  a.push_back(out.string());
  return a;
}

std::vector<std::string> palette_args(const VideoOptions& o, const fs::path& palette) {
  std::vector<std::string> a = raw_input_args(o);
  for (const char* s :
       {"-vf", "palettegen=stats_mode=full", "-frames:v", "1", "-f", "image2", "-c:v", "png", "-y"})
    a.emplace_back(s);
  a.push_back(palette.string());
  return a;
}

std::vector<std::string> gif_args(const VideoOptions& o, const fs::path& palette,
                                  const fs::path& out) {
  std::vector<std::string> a = raw_input_args(o);
  a.emplace_back("-i");
  a.push_back(palette.string());
  for (const char* s :
       {"-lavfi", "[0:v][1:v]paletteuse=dither=bayer:bayer_scale=4", "-f", "gif", "-y"})
    a.emplace_back(s);
  a.push_back(out.string());
  return a;
}

/// A frame's pixels, `width` x 4 bytes per row, into `out` (cairo's rows may be padded).
void pack_rows(const detail::FrameRenderer& r, std::vector<unsigned char>& out) {
  const std::size_t row = static_cast<std::size_t>(r.width()) * 4;
  out.resize(row * r.height());
  const unsigned char* src = r.pixels();
  for (int y = 0; y < r.height(); ++y)
    std::copy_n(src + static_cast<std::size_t>(y) * r.stride(), row, out.data() + y * row);
}

void check_stop(const VideoOptions& o) {
  if (o.stop != nullptr && o.stop->load(std::memory_order_relaxed))
    throw VideoInterrupted("interrupted: no video written");
}

/// Draws frames `frames` (indices into the video's frames) and pipes them to `encoder`.
void encode_frames(const RunData& run, const VideoOptions& o,
                   const std::vector<std::size_t>& frames, std::size_t total_progress,
                   std::size_t progress_offset, detail::FfmpegProcess& encoder,
                   detail::FrameRenderer& renderer) {
  std::vector<unsigned char> buffer;
  const double t0 = run.robots.t.front();
  const double dt_video = o.speed / o.fps;  // simulated seconds per video frame
  for (std::size_t j = 0; j < frames.size(); ++j) {
    check_stop(o);
    renderer.draw(t0 + static_cast<double>(frames[j]) * dt_video);
    if (renderer.stride() == renderer.width() * 4) {
      encoder.write(renderer.pixels(),
                    static_cast<std::size_t>(renderer.stride()) * renderer.height());
    } else {
      pack_rows(renderer, buffer);
      encoder.write(buffer.data(), buffer.size());
    }
    if (o.on_frame) o.on_frame(progress_offset + j + 1, total_progress);
  }
}

}  // namespace

void VideoOptions::validate() const {
  if (fps < 1 || fps > 240)
    throw std::invalid_argument(fmt::format("video fps: {} is not in [1, 240]", fps));
  if (!(speed > 0) || !std::isfinite(speed))
    throw std::invalid_argument(
        fmt::format("video speed: {} is not a finite number > 0 (simulated s per video s)", speed));
  for (const auto& [name, v] : {std::pair{"width", width_px}, std::pair{"height", height_px}}) {
    if (v < kMinSidePx || v > kMaxSidePx)
      throw std::invalid_argument(
          fmt::format("video {}: {} px is not in [{}, {}]", name, v, kMinSidePx, kMaxSidePx));
    if (v % 2 != 0)
      throw std::invalid_argument(fmt::format(
          "video {}: {} px is odd (H.264 in yuv420p needs an even frame size)", name, v));
  }
  if (!(trail_s > 0))
    throw std::invalid_argument(fmt::format("video trail: {} s is not > 0", trail_s));
  if (ffmpeg.empty()) throw std::invalid_argument("video ffmpeg: the program name is empty");
}

std::size_t video_frame_count(double duration_s, const VideoOptions& options) {
  options.validate();
  if (!(duration_s >= 0) || !std::isfinite(duration_s))
    throw std::invalid_argument(fmt::format("video: duration {} s is not >= 0", duration_s));
  // The small tolerance keeps a frame that lands on the last tick up to rounding. In double: a
  // tiny speed gives a count far beyond any integer type (or infinity), refused before the cast.
  const double frames = std::floor(duration_s * options.fps / options.speed + 1e-9) + 1;
  if (!(frames <= static_cast<double>(kMaxVideoFrames)))
    throw std::invalid_argument(fmt::format(
        "video: {:.6g} frames ({} s at {} fps and speed {}) is more than the {} a video may have; "
        "raise --speed or lower --fps",
        frames, duration_s, options.fps, options.speed, kMaxVideoFrames));
  return static_cast<std::size_t>(frames);
}

void check_video_target(const fs::path& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);  // follows a link: what the name leads to
  if (ec || st.type() == fs::file_type::not_found || st.type() == fs::file_type::regular) return;
  throw std::invalid_argument(fmt::format(
      "{}: exists and is not a regular file (a device, fifo, folder or a link to one); a video "
      "is written only to a new file or over a regular one",
      path.string()));
}

fs::path default_video_path(const fs::path& run_dir, VideoFormat format) {
  return run_dir / (format == VideoFormat::gif ? "video.gif" : "video.mp4");
}

void write_video(const fs::path& run_dir, const fs::path& path, const VideoOptions& options) {
  options.validate();
  write_video(load_run(run_dir), path, options);
}

void write_video(const RunData& run, const fs::path& path, const VideoOptions& options) {
  options.validate();
  if (run.robots.ticks() == 0)
    throw std::invalid_argument(fmt::format("{}: the run has no log tick", run.dir.string()));
  check_video_target(path);
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  if (!fs::is_directory(dir))
    throw fs::filesystem_error("cannot write the video", path,
                               std::make_error_code(std::errc::no_such_file_or_directory));
  // Hidden names in the same folder (one rename at the end), unique to this process.
  const std::string stem = "." + path.filename().string() + fmt::format(".tmp-{}", ::getpid());
  const fs::path temp = dir / stem, palette = dir / (stem + ".palette.png"),
                 log = dir / (stem + ".log");
  TempFiles cleanup({temp, palette, log});

  const std::size_t n = video_frame_count(run.robots.t.back() - run.robots.t.front(), options);
  std::vector<std::size_t> all(n);
  for (std::size_t j = 0; j < n; ++j) all[j] = j;
  detail::FrameRenderer renderer(run, options);
  if (options.format == VideoFormat::mp4) {
    detail::FfmpegProcess encoder(options.ffmpeg, mp4_args(options, temp), log);
    encode_frames(run, options, all, n, 0, encoder, renderer);
    check_stop(options);
    encoder.finish();
  } else {
    // Two passes: a palette from a sample of frames, then every frame mapped onto it (one pass
    // with palettegen would hold every frame in memory until the end).
    std::vector<std::size_t> sample;
    for (std::size_t k = 0; k < std::min(n, kPaletteFrames); ++k)
      sample.push_back(n <= kPaletteFrames ? k : k * (n - 1) / (kPaletteFrames - 1));
    const std::size_t total = sample.size() + n;
    {
      detail::FfmpegProcess pass1(options.ffmpeg, palette_args(options, palette), log);
      encode_frames(run, options, sample, total, 0, pass1, renderer);
      check_stop(options);
      pass1.finish();
    }
    detail::FfmpegProcess pass2(options.ffmpeg, gif_args(options, palette, temp), log);
    encode_frames(run, options, all, total, sample.size(), pass2, renderer);
    check_stop(options);
    pass2.finish();
  }
  if (!fs::is_regular_file(temp) || fs::file_size(temp) == 0)
    throw VideoEncodingFailed(options.ffmpeg + " wrote no video to " + temp.string());
  fs::rename(temp, path);
}

}  // namespace fleetform::plot
