#pragma once
// The `ffmpeg` program as a child process that reads raw frames on its standard input. Private
// to fleetform_plot.
//
// The child runs in a process group of its own, so a Ctrl-C at the terminal reaches only
// fleetform, which then stops it (abort) and removes what it wrote; its messages go to a log file
// that is quoted in the error when it fails.
#include <sys/types.h>

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace fleetform::plot::detail {

class FfmpegProcess {
 public:
  /// Starts `program` (looked up on PATH unless it has a '/') with `args` (argv[1...]), its
  /// stdout and stderr going to `log_file` (created or truncated).
  /// @throws VideoEncoderUnavailable when the program cannot be started;
  /// std::filesystem::filesystem_error when the log file cannot be created.
  FfmpegProcess(const std::string& program, const std::vector<std::string>& args,
                const std::filesystem::path& log_file);
  ~FfmpegProcess();  // aborts a child still running
  FfmpegProcess(const FfmpegProcess&) = delete;
  FfmpegProcess& operator=(const FfmpegProcess&) = delete;

  /// Writes `size` bytes to the child's standard input.
  /// @throws VideoEncodingFailed (VideoEncoderUnavailable for a missing encoder) when the child
  /// has stopped reading, with its log.
  void write(const unsigned char* data, std::size_t size);
  /// Closes the child's input and waits for it.
  /// @throws VideoEncodingFailed / VideoEncoderUnavailable when it did not exit with status 0.
  void finish();
  /// Stops the child (SIGTERM, then SIGKILL) and waits for it; never throws.
  void abort() noexcept;

 private:
  [[noreturn]] void fail(const std::string& what);
  int wait_child() noexcept;

  std::string program_;
  std::filesystem::path log_file_;
  pid_t pid_ = -1;
  int stdin_fd_ = -1;
};

}  // namespace fleetform::plot::detail
