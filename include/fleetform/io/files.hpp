#pragma once
// Writing files that are complete or absent: every write is checked, flushed to the disk (fsync)
// and a failure is reported with the file's path and the system's reason.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace fleetform::io {

/// A file or folder could not be written, created or moved. what() is one line naming the path and
/// the system's reason, e.g. "cannot write out/run/robots.csv: No space left on device".
class WriteError : public std::runtime_error {
 public:
  /// `action` is the verb of the message ("write", "create folder", "move ... to", ...).
  WriteError(const std::filesystem::path& path, int error_number,
             std::string_view action = "write");
  const std::filesystem::path& path() const { return path_; }
  /// The errno value (ENOSPC, EIO, EACCES, ...).
  int error_number() const { return error_number_; }

 private:
  std::filesystem::path path_;
  int error_number_;
};

/// Writes `text` to `path` (created or truncated), flushes it to the disk and closes it.
/// @throws WriteError on any failure (the file may then exist with part of the text).
void write_file(const std::filesystem::path& path, std::string_view text);

/// Writes all of `data` to the open file descriptor `fd` (retrying short writes and EINTR).
/// Returns 0, or the errno value of the failure.
int write_all(int fd, const char* data, std::size_t size);

/// fsync(fd), treating "not supported here" (EINVAL, ENOTSUP, ENOSYS: pipes, character devices,
/// some network file systems) as success. Returns 0 or the errno value of the failure.
int sync_fd(int fd);

/// Flushes a file written by someone else (e.g. a figure of a plotting library) to the disk.
/// @throws WriteError when it cannot be opened or synced.
void sync_file(const std::filesystem::path& path);

/// Flushes a folder's entries (names created, renamed or removed in it) to the disk. Best effort:
/// a folder that cannot be opened or synced is left as it is.
void sync_directory(const std::filesystem::path& dir) noexcept;

/// `text` as one safe path component: characters other than [A-Za-z0-9._-] become '-' (a run of
/// them one '-'), leading '.' and '-' and trailing '-' are removed, and the result is cut to
/// `max_length` characters. Empty when nothing usable is left (never ".", ".." or a path).
std::string safe_path_component(std::string_view text, std::size_t max_length = 100);

}  // namespace fleetform::io
