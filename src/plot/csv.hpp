#pragma once
// A small strict CSV reader for the run-folder files (docs/outputs.md): header row, ',' separator,
// '.' decimal point, "nan" for missing values. Errors name the file and the 1-based line.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace fleetform::plot::detail {

class CsvTable {
 public:
  /// Reads `path`; every column in `required` must be in the header. Every data row must have as
  /// many fields as the header.
  CsvTable(const std::filesystem::path& path, const std::vector<std::string>& required);

  std::size_t rows() const { return line_of_row_.size(); }
  /// The numeric column `name` (must be in `required`); a field that is not a number throws.
  std::vector<double> numbers(const std::string& name) const;
  /// Like numbers() but every value must be an integer.
  std::vector<int> integers(const std::string& name) const;
  std::vector<std::string> strings(const std::string& name) const;
  /// "<file>:<line>" of data row `row`, for error messages.
  std::string where(std::size_t row) const;
  const std::string& file_name() const { return file_; }

 private:
  std::size_t column(const std::string& name) const;
  std::string_view field(std::size_t row, std::size_t col) const;

  std::string file_;
  std::string text_;
  std::vector<std::string> header_;
  std::vector<std::size_t> line_of_row_;
  std::vector<std::size_t> field_begin_;  // rows x columns offsets into text_
  std::vector<std::size_t> field_end_;
};

}  // namespace fleetform::plot::detail
