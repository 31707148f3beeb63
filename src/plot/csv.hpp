#pragma once
// A small strict CSV reader for the run-folder files (docs/outputs.md): header row, ',' separator,
// '.' decimal point, "nan" for missing values. Errors name the file and the 1-based line.
// Only the requested columns are kept, parsed in one pass over the memory-mapped file (robots.csv
// of a 1,000-robot run is ~100 MB): no copy of the file, no allocation per row.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "fleetform/io/run_folder_schema.hpp"

namespace fleetform::plot::detail {

using Schema = io::run_folder::CsvFile;

/// One data row as seen by a CsvSink: the requested numeric fields (in request order) and text
/// fields (views into the file, valid only during the call).
struct CsvRow {
  const double* numbers;
  const std::string_view* texts;
  std::size_t line;  // 1-based line in the file
};

/// Receives the rows of scan_csv.
class CsvSink {
 public:
  virtual ~CsvSink() = default;
  /// Called once after the header with an upper bound on the number of data rows (for reserve).
  virtual void begin(std::size_t max_rows) { (void)max_rows; }
  virtual void row(const CsvRow& row) = 0;
};

/// Streams `path` into `sink`. The header must be exactly `schema`'s columns in order (a file
/// of another layout is refused, naming the first column that differs), every data row must have
/// as many fields as the header, and every `numeric` field must be a number (or nan). Throws
/// std::runtime_error("<file>:<line>: ..."); std::logic_error when `numeric` or `text` names a
/// column the schema lacks.
void scan_csv(const std::filesystem::path& path, const Schema& schema,
              const std::vector<std::string>& numeric, const std::vector<std::string>& text,
              CsvSink& sink);

/// The whole requested columns of a (small or medium) file.
class CsvTable {
 public:
  /// Reads every column of `path` (text columns as text, the others as numbers), whose header
  /// must be `schema`'s (see scan_csv).
  CsvTable(const std::filesystem::path& path, const Schema& schema);
  /// Reads the requested columns of `path`, whose header must be `schema`'s (see scan_csv).
  CsvTable(const std::filesystem::path& path, const Schema& schema,
           const std::vector<std::string>& numeric, const std::vector<std::string>& text = {});

  std::size_t rows() const { return line_of_row_.size(); }
  /// A numeric column (must be in `numeric`).
  const std::vector<double>& numbers(const std::string& name) const;
  /// A numeric column whose every value must be an integer.
  std::vector<int> integers(const std::string& name) const;
  /// A text column (must be in `text`).
  const std::vector<std::string>& strings(const std::string& name) const;
  /// "<file>:<line>" of data row `row`, for error messages.
  std::string where(std::size_t row) const;
  const std::string& file_name() const { return file_; }

 private:
  std::string file_;
  std::vector<std::string> numeric_names_, text_names_;
  std::vector<std::vector<double>> numeric_;
  std::vector<std::vector<std::string>> text_;
  std::vector<std::size_t> line_of_row_;
};

/// Checks that `v` (read from `file` at `line`, column `column`) is an integer; returns it.
int checked_integer(double v, const std::string& file, std::size_t line, const char* column);

}  // namespace fleetform::plot::detail
