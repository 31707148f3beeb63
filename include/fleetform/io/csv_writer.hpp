#pragma once
// Buffered CSV writer: rows are formatted into a reusable buffer (no allocation per row once it
// has grown) and flushed to the file in large blocks, so a run that stops early still leaves
// every row written so far on disk after flush() or destruction.
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

namespace fleetform::io {

class CsvWriter {
 public:
  /// Creates (truncates) the file and writes the header line; throws std::runtime_error on failure.
  CsvWriter(const std::filesystem::path& path, std::string_view header);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  /// Appends one field; fields of a row are separated by commas.
  CsvWriter& field(double value);  // up to 9 significant digits, "nan" for NaN
  CsvWriter& field(long long value);
  CsvWriter& field(int value) { return field(static_cast<long long>(value)); }
  CsvWriter& field(std::string_view text);
  /// Ends the row.
  void end_row();
  void flush();
  const std::filesystem::path& path() const { return path_; }

 private:
  void separator();
  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
  std::string buffer_;
  bool row_started_ = false;
};

/// Formats a double as the CSV files do ("%.9g", "nan", "inf", "-inf").
std::string format_number(double value);

}  // namespace fleetform::io
