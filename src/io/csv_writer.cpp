#include "fleetform/io/csv_writer.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstring>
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
    fmt::format_to(std::back_inserter(out), "{:.9g}", value);
  }
}
}  // namespace

CsvWriter::CsvWriter(const std::filesystem::path& path, std::string_view header) : path_(path) {
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) {
    throw std::runtime_error("cannot write " + path.string() + ": " + std::strerror(errno));
  }
  buffer_.reserve(kFlushBytes + 4096);
  buffer_.append(header);
  buffer_.push_back('\n');
}

CsvWriter::~CsvWriter() {
  if (file_) {
    flush();
    std::fclose(file_);
  }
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
  if (!buffer_.empty()) {
    if (std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size()) {
      throw std::runtime_error("write failed on " + path_.string());
    }
    buffer_.clear();
  }
  std::fflush(file_);
}

std::string format_number(double value) {
  std::string out;
  append_number(out, value);
  return out;
}

}  // namespace fleetform::io
