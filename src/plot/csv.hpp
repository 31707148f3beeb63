#pragma once
// A small strict CSV reader for the run-folder files (docs/outputs.md): header row, ',' separator,
// '.' decimal point, "nan" for missing values. Errors name the file and the 1-based line.
// Only the requested columns are kept, parsed in one pass (robots.csv of a 1,000-robot run has
// millions of rows).
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace fleetform::plot::detail {

class CsvTable {
 public:
  /// Reads `path`; every column in `numeric` and `text` must be in the header, every data row must
  /// have as many fields as the header, and every `numeric` field must be a number (or nan).
  CsvTable(const std::filesystem::path& path, const std::vector<std::string>& numeric,
           const std::vector<std::string>& text = {});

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

}  // namespace fleetform::plot::detail
