#include "fleetform/io/csv_writer.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>

namespace fleetform::io {
namespace {
constexpr std::size_t kFlushBytes = 1 << 20;

void append_number(std::string& out, double value) {
  if (std::isnan(value)) {
    out += "nan";
  } else if (std::isinf(value)) {
    out += value > 0 ? "inf" : "-inf";
  } else {
    // std::to_chars with a precision is printf's %.9g (the same text as fmt's {:.9g}), about
    // 1.5 times as fast as formatting through a back_inserter: robots.csv of a large fleet.
    char digits[32];
    const std::to_chars_result r =
        std::to_chars(digits, digits + sizeof digits, value, std::chars_format::general, 9);
    out.append(digits, r.ptr);
  }
}
}  // namespace

CsvWriter::CsvWriter(const std::filesystem::path& path, std::string_view header) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd_ < 0) throw WriteError(path, errno);
  buffer_.reserve(kFlushBytes + 4096);
  buffer_.append(header);
  buffer_.push_back('\n');
}

CsvWriter::~CsvWriter() {
  if (fd_ < 0) return;
  if (error_ == 0) (void)write_all(fd_, buffer_.data(), buffer_.size());
  ::close(fd_);
}

void CsvWriter::separator() {
  if (row_started_) buffer_.push_back(',');
  row_started_ = true;
}

CsvWriter& CsvWriter::field(double value) {
  separator();
  append_number(buffer_, value);
  return *this;
}

CsvWriter& CsvWriter::field(long long value) {
  separator();
  fmt::format_to(std::back_inserter(buffer_), "{}", value);
  return *this;
}

CsvWriter& CsvWriter::field(std::string_view text) {
  separator();
  buffer_.append(text);
  return *this;
}

void CsvWriter::end_row() {
  buffer_.push_back('\n');
  row_started_ = false;
  if (buffer_.size() >= kFlushBytes) flush();
}

void CsvWriter::flush() {
  if (error_ == 0 && fd_ >= 0 && !buffer_.empty()) {
    error_ = write_all(fd_, buffer_.data(), buffer_.size());
    if (error_ == 0) buffer_.clear();
  }
  if (error_ != 0) throw WriteError(path_, error_);
}

void CsvWriter::close() {
  if (fd_ < 0) return;
  if (error_ == 0) error_ = write_all(fd_, buffer_.data(), buffer_.size());
  if (error_ == 0) error_ = sync_fd(fd_);
  if (::close(fd_) != 0 && error_ == 0 && errno != EINTR) error_ = errno;
  fd_ = -1;
  buffer_.clear();
  if (error_ != 0) throw WriteError(path_, error_);
}

std::string format_number(double value) {
  std::string out;
  append_number(out, value);
  return out;
}

}  // namespace fleetform::io
