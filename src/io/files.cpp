#include "fleetform/io/files.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace fleetform::io {

WriteError::WriteError(const std::filesystem::path& path, int error_number, std::string_view action)
    : std::runtime_error("cannot " + std::string(action) + " " + path.string() + ": " +
                         std::strerror(error_number)),
      path_(path),
      error_number_(error_number) {}

int write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (n == 0) return EIO;  // no progress: treat as an I/O error rather than loop forever
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return 0;
}

int sync_fd(int fd) {
  while (::fsync(fd) != 0) {
    if (errno == EINTR) continue;
    if (errno == EINVAL || errno == ENOTSUP || errno == ENOSYS) return 0;
    return errno;
  }
  return 0;
}

void write_file(const std::filesystem::path& path, std::string_view text) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) throw WriteError(path, errno);
  int error = write_all(fd, text.data(), text.size());
  if (error == 0) error = sync_fd(fd);
  if (::close(fd) != 0 && error == 0 && errno != EINTR) error = errno;
  if (error != 0) throw WriteError(path, error);
}

void sync_file(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw WriteError(path, errno, "flush");
  const int error = sync_fd(fd);
  ::close(fd);
  if (error != 0) throw WriteError(path, error, "flush");
}

void sync_directory(const std::filesystem::path& dir) noexcept {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  (void)sync_fd(fd);
  ::close(fd);
}

std::string safe_path_component(std::string_view text, std::size_t max_length) {
  std::string out;
  bool replaced = false;  // the last character written is a replacement '-'
  for (const char c : text) {
    const bool keep = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                      c == '.' || c == '_' || c == '-';
    if (keep) {
      out.push_back(c);
      replaced = false;
    } else if (!replaced) {
      out.push_back('-');
      replaced = true;
    }
  }
  const std::size_t first = out.find_first_not_of(".-");
  if (first == std::string::npos) return {};
  out.erase(0, first);
  if (out.size() > max_length) out.resize(max_length);
  while (!out.empty() && out.back() == '-') out.pop_back();
  return out;
}

}  // namespace fleetform::io
