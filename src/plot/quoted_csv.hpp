#pragma once
// A small reader for the study files (results.csv, summary.csv): RFC 4180 CSV, i.e. fields in
// double quotes may hold commas, line breaks and doubled quotes (""). Unlike csv.hpp (the run
// folders' large numeric files) it keeps every field as text. Errors name the file and the
// 1-based line. Private to fleetform_plot.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace fleetform::plot::detail {

struct QuotedCsv {
  struct Row {
    std::vector<std::string> fields;  // as many as the header has
    std::size_t line = 0;             // 1-based line where the record starts
  };
  std::string file;  // the file name, for messages
  std::vector<std::string> header;
  std::vector<Row> rows;

  /// The index of header column `name`; throws std::runtime_error("<file>:1: header has no
  /// column '<name>'").
  std::size_t column(const std::string& name) const;
  /// "<file>:<line>" of data row `row`.
  std::string where(std::size_t row) const;
};

/// Reads `path`: a header row, then data rows with as many fields as the header ("\n" or "\r\n"
/// line ends, blank lines skipped). Throws std::runtime_error("<file>:<line>: ...") for a missing
/// or empty file, a header without one of the `required` columns, an unterminated quoted field,
/// text after a closing quote, a quote inside an unquoted field or a wrong number of fields.
QuotedCsv read_quoted_csv(const std::filesystem::path& path,
                          const std::vector<std::string>& required = {});

}  // namespace fleetform::plot::detail
