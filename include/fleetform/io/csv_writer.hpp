#pragma once
// Buffered CSV writer: rows are formatted into a reusable buffer (no allocation per row once it
// has grown) and written to the file in large blocks. Every write is checked: a failure (a full
// disk, an I/O error) throws io::WriteError naming the file, so a file is never silently cut short.
// close() flushes the rows to the disk (fsync) and reports the last errors.
#include <filesystem>
#include <string>
#include <string_view>

#include "fleetform/io/files.hpp"

namespace fleetform::io {

/// CSV rows formatted in memory, in the files' format: for formatting parts of a large file on
/// several threads at once, then appending them in order (CsvWriter::append). The buffer is kept
/// by clear(): no allocation per row once it has grown.
class CsvRows {
 public:
  CsvRows& field(double value);  // up to 9 significant digits ("%.9g"), "nan" for NaN
  CsvRows& field(long long value);
  CsvRows& field(int value) { return field(static_cast<long long>(value)); }
  CsvRows& field(std::string_view text);  // as it is (already CSV: a number, a quoted text)
  /// A free text (a robot's name): in double quotes, its quotes doubled (RFC 4180), when it holds
  /// a comma, a quote or a line break; as it is otherwise.
  CsvRows& text_field(std::string_view text);
  void end_row();
  /// Appends the complete rows of `rows`. @pre no row is started here (else std::logic_error).
  void append(const CsvRows& rows);
  bool row_started() const { return row_started_; }
  void clear();
  void reserve(std::size_t bytes) { text_.reserve(bytes); }
  std::string_view text() const { return text_; }
  std::size_t size() const { return text_.size(); }

 private:
  void separator();
  std::string text_;
  bool row_started_ = false;
};

class CsvWriter {
 public:
  /// Creates (truncates) the file and buffers the header line.
  /// @throws WriteError when the file cannot be created.
  CsvWriter(const std::filesystem::path& path, std::string_view header);
  /// Writes what is still buffered and closes the file, ignoring errors (call close() to see them).
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  /// Appends one field; fields of a row are separated by commas.
  CsvWriter& field(double value);  // up to 9 significant digits, "nan" for NaN
  CsvWriter& field(long long value);
  CsvWriter& field(int value) { return field(static_cast<long long>(value)); }
  CsvWriter& field(std::string_view text);
  CsvWriter& text_field(std::string_view text);  // quoted as CsvRows::text_field
  /// Ends the row (and writes the buffer to the file once it holds about 1 MiB).
  /// @throws WriteError when that write fails.
  void end_row();
  /// Appends complete rows formatted elsewhere. @pre no row is started (else std::logic_error).
  /// @throws WriteError when writing the buffer fails.
  void append(const CsvRows& rows);
  /// Writes the buffered rows to the file. @throws WriteError on failure.
  void flush();
  /// flush(), then fsync and close the file. Later calls do nothing.
  /// @throws WriteError on failure (the file is closed either way).
  void close();
  const std::filesystem::path& path() const { return path_; }

 private:
  void flush_if_full();
  std::filesystem::path path_;
  int fd_ = -1;
  CsvRows buffer_;
  int error_ = 0;  // errno of the first failed write: later writes fail with it at once
};

/// Formats a double as the CSV files do ("%.9g", "nan", "inf", "-inf").
std::string format_number(double value);

}  // namespace fleetform::io
