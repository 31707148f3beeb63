#pragma once
// `fleetform plot RUN --video [FILE] --gif [FILE] [--fps N] [--speed X] [--video-size WxH]
// [--trail S] [--quiet]`: an MP4 and/or a GIF of a run folder (docs/outputs.md, "Videos").
#include <CLI/CLI.hpp>
#include <atomic>
#include <string>
#include <vector>

namespace fleetform::cli {

struct VideoArgs {
  CLI::Option* video = nullptr;      // --video [FILE]
  CLI::Option* gif = nullptr;        // --gif [FILE]
  std::string video_file, gif_file;  // empty: RUN/video.mp4, RUN/video.gif
  int fps = 30;
  double speed = 1.0;
  std::string size = "1280x720";
  double trail_s = 20.0;
  bool quiet = false;
  /// The options that only make sense with a video (refused without --video or --gif).
  std::vector<CLI::Option*> video_only;

  bool wanted() const { return video->count() > 0 || gif->count() > 0; }
};

/// Adds the video options to the `plot` subcommand.
void add_video_options(CLI::App& plot, VideoArgs& args);

/// True when an option of the videos was given without --video or --gif (a command-line error).
bool video_options_without_video(const VideoArgs& args);

/// Writes the videos asked for. Exit status: 0 written; 2 bad options; 4 ffmpeg missing or
/// failing, or the file cannot be written; -1 stopped by `stop` (the caller reports the signal).
/// Nothing is left under a video's final name unless it is complete.
int command_video(const std::string& run_dir, const VideoArgs& args, const std::atomic<bool>& stop);

}  // namespace fleetform::cli
