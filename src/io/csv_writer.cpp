#include "fleetform/io/csv_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <stdexcept>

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

CsvRows& CsvRows::field(double value) {
  separator();
  append_number(text_, value);
  return *this;
}

CsvRows& CsvRows::field(long long value) {
  separator();
  char digits[24];
  const std::to_chars_result r = std::to_chars(digits, digits + sizeof digits, value);
  text_.append(digits, r.ptr);
  return *this;
}

CsvRows& CsvRows::field(std::string_view text) {
  separator();
  text_.append(text);
  return *this;
}

CsvRows& CsvRows::text_field(std::string_view text) {
  separator();
  // RFC 4180: a text with a comma, a quote or a line break is written in double quotes, its
  // quotes doubled; any other text as it is (so files without such texts are unchanged).
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) {
    text_.append(text);
    return *this;
  }
  text_.push_back('"');
  for (const char c : text) {
    if (c == '"') text_.push_back('"');
    text_.push_back(c);
  }
  text_.push_back('"');
  return *this;
}

void CsvRows::end_row() {
  text_.push_back('\n');
  row_started_ = false;
}

void CsvRows::append(const CsvRows& rows) {
  if (row_started_) throw std::logic_error("CsvRows::append: a row is started");
  text_.append(rows.text_);
}

void CsvRows::clear() {
  text_.clear();
  row_started_ = false;
}

void CsvRows::separator() {
  if (row_started_) text_.push_back(',');
  row_started_ = true;
}

CsvWriter::CsvWriter(const std::filesystem::path& path, std::string_view header) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd_ < 0) throw WriteError(path, errno);
  buffer_.reserve(kFlushBytes + 4096);
  buffer_.field(header);
  buffer_.end_row();
}

CsvWriter::~CsvWriter() {
  if (fd_ < 0) return;
  if (error_ == 0) (void)write_all(fd_, buffer_.text().data(), buffer_.size());
  ::close(fd_);
}

CsvWriter& CsvWriter::field(double value) {
  buffer_.field(value);
  return *this;
}

CsvWriter& CsvWriter::field(long long value) {
  buffer_.field(value);
  return *this;
}

CsvWriter& CsvWriter::field(std::string_view text) {
  buffer_.field(text);
  return *this;
}

CsvWriter& CsvWriter::text_field(std::string_view text) {
  buffer_.text_field(text);
  return *this;
}

void CsvWriter::end_row() {
  buffer_.end_row();
  flush_if_full();
}

void CsvWriter::append(const CsvRows& rows) {
  if (buffer_.row_started()) {
    throw std::logic_error("CsvWriter::append: a row of " + path_.string() + " is not ended");
  }
  // Large blocks go straight to the file (after what is buffered), small ones into the buffer.
  if (rows.size() >= kFlushBytes) {
    flush();
    error_ = write_all(fd_, rows.text().data(), rows.size());
    if (error_ != 0) throw WriteError(path_, error_);
    return;
  }
  buffer_.append(rows);
  flush_if_full();
}

void CsvWriter::flush_if_full() {
  if (buffer_.size() >= kFlushBytes) flush();
}

void CsvWriter::flush() {
  if (error_ == 0 && fd_ >= 0 && buffer_.size() > 0) {
    error_ = write_all(fd_, buffer_.text().data(), buffer_.size());
    if (error_ == 0) buffer_.clear();
  }
  if (error_ != 0) throw WriteError(path_, error_);
}

void CsvWriter::close() {
  if (fd_ < 0) return;
  if (error_ == 0) error_ = write_all(fd_, buffer_.text().data(), buffer_.size());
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
