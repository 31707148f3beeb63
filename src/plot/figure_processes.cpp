// draw_in_processes (figure_processes.hpp): fork, a pipe per child for its first error, waitpid.
#include "plot/figure_processes.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "fleetform/io/files.hpp"

namespace fleetform::plot {
namespace {

/// The first failure of one process: its task, message and, for a file that could not be
/// written, what the caller needs to tell a write failure from any other (the exception's type is
/// rebuilt in the calling process).
struct Failure {
  enum Kind { other = 0, write = 1, filesystem = 2 };
  std::size_t task = 0;
  int kind = other;
  int error_number = 0;
  std::string path;
  std::string message;

  static Failure of(std::size_t task, const std::exception& e) {
    Failure f{task, other, 0, {}, e.what()};
    if (const auto* w = dynamic_cast<const io::WriteError*>(&e)) {
      f.kind = write;
      f.error_number = w->error_number();
      f.path = w->path().string();
    } else if (const auto* fe = dynamic_cast<const std::filesystem::filesystem_error*>(&e)) {
      f.kind = filesystem;
      f.error_number = fe->code().value();
      f.path = fe->path1().string();
    }
    return f;
  }
  /// One line of numbers (task, kind, errno, the path's length), the path, the message.
  std::string encode() const {
    return std::to_string(task) + " " + std::to_string(kind) + " " + std::to_string(error_number) +
           " " + std::to_string(path.size()) + "\n" + path + message;
  }
  static Failure decode(const std::string& text) {
    Failure f;
    std::size_t path_size = 0;
    std::istringstream head(text.substr(0, text.find('\n')));
    head >> f.task >> f.kind >> f.error_number >> path_size;
    const std::size_t body = text.find('\n') + 1;
    f.path = text.substr(body, path_size);
    f.message = text.substr(body + path_size);
    return f;
  }
  [[noreturn]] void rethrow() const {
    if (kind == write) throw io::WriteError(path, error_number);
    if (kind == filesystem) {
      throw std::filesystem::filesystem_error(
          message, path, std::error_code(error_number, std::generic_category()));
    }
    throw std::runtime_error(message);
  }
};

/// Draws the tasks of process `slot` (slot, slot + jobs, ...); the first failure, if any.
std::optional<Failure> draw_share(std::size_t tasks, std::size_t jobs, std::size_t slot,
                                  const std::function<void(std::size_t)>& draw) {
  std::optional<Failure> first;
  for (std::size_t i = slot; i < tasks; i += jobs) {
    try {
      draw(i);
    } catch (const std::exception& e) {
      if (!first) first = Failure::of(i, e);
    } catch (...) {
      if (!first) first = Failure{i, Failure::other, 0, {}, "unknown error"};
    }
  }
  return first;
}

void write_all(int fd, const std::string& text) {
  std::size_t off = 0;
  while (off < text.size()) {
    const ssize_t n = ::write(fd, text.data() + off, text.size() - off);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    off += static_cast<std::size_t>(n);
  }
}

std::string read_all(int fd) {
  std::string text;
  char buffer[4096];
  while (true) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return text;
    text.append(buffer, static_cast<std::size_t>(n));
  }
}

struct Child {
  pid_t pid = -1;
  int fd = -1;  // read end of its pipe
  std::size_t slot = 0;
};

}  // namespace

void draw_in_processes(std::size_t tasks, int jobs_wanted,
                       const std::function<void(std::size_t)>& draw) {
  const std::size_t jobs =
      std::min<std::size_t>(tasks, static_cast<std::size_t>(std::max(1, jobs_wanted)));
  std::vector<Child> children;
  std::vector<std::size_t> own_slots{0};
  for (std::size_t slot = 1; slot < jobs; ++slot) {
    int fds[2];
    if (::pipe(fds) != 0) {
      own_slots.push_back(slot);  // no pipe: this process draws that share too
      continue;
    }
    std::fflush(nullptr);  // nothing buffered is written twice
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::close(fds[0]);
      const std::optional<Failure> failure = draw_share(tasks, jobs, slot, draw);
      if (failure) write_all(fds[1], failure->encode());
      ::close(fds[1]);
      ::_exit(failure ? 1 : 0);  // no atexit handlers, no stdio flush of the parent's buffers
    }
    ::close(fds[1]);
    if (pid < 0) {
      ::close(fds[0]);
      own_slots.push_back(slot);
      continue;
    }
    children.push_back({pid, fds[0], slot});
  }
  std::optional<Failure> first;
  auto keep = [&](const std::optional<Failure>& f) {
    if (f && (!first || f->task < first->task)) first = f;
  };
  for (std::size_t slot : own_slots) keep(draw_share(tasks, jobs, slot, draw));
  for (const Child& c : children) {
    const std::string report = read_all(c.fd);
    ::close(c.fd);
    int status = 0;
    while (::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (!report.empty()) {
      keep(Failure::decode(report));
    } else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      keep(Failure{c.slot,
                   Failure::other,
                   0,
                   {},
                   "a figure process (pid " + std::to_string(c.pid) +
                       ") died without reporting (status " + std::to_string(status) + ")"});
    }
  }
  if (first) first->rethrow();
}

}  // namespace fleetform::plot
