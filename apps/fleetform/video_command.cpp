#include "video_command.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <array>
#include <charconv>
#include <filesystem>
#include <iostream>
#include <optional>

#include "fleetform/plot/video.hpp"
#include "progress.hpp"

namespace fleetform::cli {

namespace {

constexpr int kExitBadInput = 2;
constexpr int kExitWriteFailed = 4;

/// "1280x720" -> (1280, 720); nullopt for anything else.
std::optional<std::pair<int, int>> parse_size(const std::string& text) {
  const std::size_t x = text.find('x');
  if (x == std::string::npos) return std::nullopt;
  int w = 0, h = 0;
  const char* begin = text.data();
  const char* mid = begin + x;
  const char* end = begin + text.size();
  const auto [p1, e1] = std::from_chars(begin, mid, w);
  const auto [p2, e2] = std::from_chars(mid + 1, end, h);
  if (e1 != std::errc() || p1 != mid || e2 != std::errc() || p2 != end || x == 0)
    return std::nullopt;
  return std::pair{w, h};
}

struct Job {
  bool wanted;
  plot::VideoFormat format;
  std::filesystem::path file;
};

/// The videos asked for, each with its file (the run folder's default when none is given).
std::array<Job, 2> jobs(const VideoArgs& a, const std::string& run_dir) {
  const auto file = [&](const std::string& given, plot::VideoFormat format) {
    return given.empty() ? plot::default_video_path(run_dir, format) : std::filesystem::path(given);
  };
  return {
      Job{a.video->count() > 0, plot::VideoFormat::mp4, file(a.video_file, plot::VideoFormat::mp4)},
      Job{a.gif->count() > 0, plot::VideoFormat::gif, file(a.gif_file, plot::VideoFormat::gif)}};
}

}  // namespace

void add_video_options(CLI::App& plot, VideoArgs& a) {
  a.video = plot.add_option("--video", a.video_file,
                            "Write an MP4 (H.264) of the run (default FILE: RUN/video.mp4)")
                ->expected(0, 1);
  a.gif =
      plot.add_option("--gif", a.gif_file, "Write a GIF of the run (default FILE: RUN/video.gif)")
          ->expected(0, 1);
  a.video_only = {
      plot.add_option("--fps", a.fps, "Video frames per second, 1 to 240 (default 30)"),
      plot.add_option("--speed", a.speed,
                      "Simulated seconds per video second (default 1; 10: ten times faster)"),
      plot.add_option("--video-size", a.size,
                      "Video frame size WxH, even, 64 to 7680 (default 1280x720)"),
      plot.add_option("--trail", a.trail_s,
                      "Trail length in simulated seconds (default 20; inf: the whole path)"),
      plot.add_flag("-q,--quiet", a.quiet, "No progress bar"),
  };
}

bool video_options_without_video(const VideoArgs& a) {
  if (a.wanted()) return false;
  for (const CLI::Option* o : a.video_only)
    if (o->count() > 0) return true;
  return false;
}

int command_video(const std::string& run_dir, const VideoArgs& a, const std::atomic<bool>& stop) {
  plot::VideoOptions options;
  options.fps = a.fps;
  options.speed = a.speed;
  options.trail_s = a.trail_s;
  options.stop = &stop;
  const auto size = parse_size(a.size);
  if (!size) {
    std::cerr << fmt::format("fleetform: --video-size: '{}' is not WxH (e.g. 1280x720)\n", a.size);
    return kExitBadInput;
  }
  options.width_px = size->first;
  options.height_px = size->second;
  try {
    options.validate();
  } catch (const std::invalid_argument& e) {
    std::cerr << "fleetform: " << e.what() << "\n";
    return kExitBadInput;
  }
  const plot::RunData run = plot::load_run(run_dir);
  try {
    // Every refusal before any encoding: the frame count, and each target's kind of file.
    if (run.robots.ticks() > 0)
      plot::video_frame_count(run.robots.t.back() - run.robots.t.front(), options);
    for (const Job& job : jobs(a, run_dir)) {
      if (job.wanted) plot::check_video_target(job.file);
    }
  } catch (const std::invalid_argument& e) {
    std::cerr << "fleetform: " << e.what() << "\n";
    return kExitBadInput;
  }
  FractionBar bar(!a.quiet && ::isatty(STDERR_FILENO) == 1);
  options.on_frame = [&bar](std::size_t done, std::size_t total) {
    bar.update(static_cast<double>(done) / static_cast<double>(total));
  };
  for (const Job& job : jobs(a, run_dir)) {
    if (!job.wanted) continue;
    options.format = job.format;
    const std::filesystem::path& file = job.file;
    bar.restart();
    try {
      plot::write_video(run, file, options);
    } catch (const std::invalid_argument& e) {
      bar.clear();
      std::cerr << "fleetform: " << e.what() << "\n";
      return kExitBadInput;
    } catch (const plot::VideoInterrupted&) {
      bar.clear();
      return -1;
    } catch (const plot::VideoEncoderUnavailable& e) {
      bar.clear();
      std::cerr << "fleetform: cannot write " << file.string() << ": " << e.what() << "\n";
      return kExitWriteFailed;
    } catch (const plot::VideoEncodingFailed& e) {
      bar.clear();
      std::cerr << "fleetform: cannot write " << file.string() << ": " << e.what() << "\n";
      return kExitWriteFailed;
    } catch (const std::filesystem::filesystem_error& e) {
      bar.clear();
      std::cerr << "fleetform: cannot write " << file.string() << ": " << e.code().message()
                << "\n";
      return kExitWriteFailed;
    }
    bar.clear();
    std::cout << "wrote " << file.string() << "\n";
  }
  return 0;
}

}  // namespace fleetform::cli
