#include "plot/video_encoder.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>
#include <thread>

#include "fleetform/plot/video.hpp"

extern char** environ;

namespace fleetform::plot::detail {

namespace {

/// The last lines of the child's log (at most ~1.5 kB), for an error message.
std::string log_tail(const std::filesystem::path& log) {
  std::ifstream in(log, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  if (text.size() > 1500) text = "..." + text.substr(text.size() - 1500);
  return text;
}

/// Writes with SIGPIPE blocked in this thread, so that a child that stopped reading makes write()
/// fail with EPIPE instead of killing the process; a SIGPIPE raised meanwhile is consumed.
class SigpipeBlock {
 public:
  SigpipeBlock() {
    sigemptyset(&pipe_);
    sigaddset(&pipe_, SIGPIPE);
    sigset_t pending;
    sigpending(&pending);
    was_pending_ = sigismember(&pending, SIGPIPE) == 1;
    pthread_sigmask(SIG_BLOCK, &pipe_, &old_);
  }
  ~SigpipeBlock() {
    if (!was_pending_) {
      const timespec zero{0, 0};
      while (sigtimedwait(&pipe_, nullptr, &zero) == SIGPIPE) {
      }
    }
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }
  SigpipeBlock(const SigpipeBlock&) = delete;
  SigpipeBlock& operator=(const SigpipeBlock&) = delete;

 private:
  sigset_t pipe_{}, old_{};
  bool was_pending_ = false;
};

/// Closes a file descriptor on scope exit unless released.
struct FdGuard {
  int fd = -1;
  ~FdGuard() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

FfmpegProcess::FfmpegProcess(const std::string& program, const std::vector<std::string>& args,
                             const std::filesystem::path& log_file)
    : program_(program), log_file_(log_file) {
  FdGuard log{::open(log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644)};
  if (log.fd < 0)
    throw std::filesystem::filesystem_error("cannot write", log_file,
                                            std::error_code(errno, std::generic_category()));
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    throw std::system_error(errno, std::generic_category(), "video: pipe");
  FdGuard read_end{fds[0]}, write_end{fds[1]};

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, read_end.fd, STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&actions, log.fd, STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, log.fd, STDERR_FILENO);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  // Own process group (a terminal's Ctrl-C is for fleetform to handle), default signal actions
  // and an empty mask whatever the caller had.
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  for (const int s : {SIGINT, SIGTERM, SIGPIPE, SIGHUP}) sigaddset(&defaults, s);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(&attr,
                           POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(program.c_str()));
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const int rc = ::posix_spawnp(&pid_, program.c_str(), &actions, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) {
    pid_ = -1;
    throw VideoEncoderUnavailable(
        "cannot run '" + program + "': " + std::strerror(rc) +
        (rc == ENOENT ? " (install FFmpeg: the Debian package ffmpeg, see scripts/setup.sh)" : ""));
  }
  stdin_fd_ = write_end.fd;
  write_end.fd = -1;
}

FfmpegProcess::~FfmpegProcess() {
  abort();
}

void FfmpegProcess::fail(const std::string& what) {
  const std::string log = log_tail(log_file_);
  const std::string message = program_ + " " + what + (log.empty() ? "" : ":\n" + log);
  // A build of FFmpeg without the encoder (e.g. no libx264) cannot make this video at all.
  if (log.find("Unknown encoder") != std::string::npos ||
      log.find("Encoder not found") != std::string::npos)
    throw VideoEncoderUnavailable(message);
  throw VideoEncodingFailed(message);
}

void FfmpegProcess::write(const unsigned char* data, std::size_t size) {
  if (stdin_fd_ < 0) throw std::logic_error("FfmpegProcess::write after finish");
  SigpipeBlock block;
  while (size > 0) {
    const ssize_t n = ::write(stdin_fd_, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = errno;
      ::close(stdin_fd_);
      stdin_fd_ = -1;
      const int status = wait_child();
      fail(err == EPIPE ? "stopped reading frames (exit status " + std::to_string(status) + ")"
                        : std::string("input: ") + std::strerror(err));
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

void FfmpegProcess::finish() {
  if (stdin_fd_ >= 0) {
    ::close(stdin_fd_);
    stdin_fd_ = -1;
  }
  const int status = wait_child();
  if (status != 0) fail("failed (exit status " + std::to_string(status) + ")");
}

/// Waits for the child; its exit status, 128 + the signal that ended it, or -1.
int FfmpegProcess::wait_child() noexcept {
  if (pid_ < 0) return -1;
  int status = 0;
  pid_t r;
  do r = ::waitpid(pid_, &status, 0);
  while (r < 0 && errno == EINTR);
  pid_ = -1;
  if (r < 0) return -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

void FfmpegProcess::abort() noexcept {
  if (stdin_fd_ >= 0) {
    ::close(stdin_fd_);
    stdin_fd_ = -1;
  }
  if (pid_ < 0) return;
  ::kill(pid_, SIGTERM);
  // ffmpeg ends within a moment of SIGTERM; one that does not is killed after 2 s.
  for (int i = 0; i < 200; ++i) {
    int status = 0;
    const pid_t r = ::waitpid(pid_, &status, WNOHANG);
    if (r == pid_ || (r < 0 && errno != EINTR)) {
      pid_ = -1;
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(pid_, SIGKILL);
  wait_child();
}

}  // namespace fleetform::plot::detail
