#include "plot/quoted_csv.hpp"

#include <fmt/format.h>

#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string_view>

namespace fleetform::plot::detail {

std::size_t QuotedCsv::column(const std::string& name) const {
  for (std::size_t c = 0; c < header.size(); ++c)
    if (header[c] == name) return c;
  throw std::runtime_error(fmt::format("{}:1: header has no column '{}'", file, name));
}

std::string QuotedCsv::where(std::size_t row) const {
  return fmt::format("{}:{}", file, rows.at(row).line);
}

QuotedCsv read_quoted_csv(const std::filesystem::path& path,
                          const std::vector<std::string>& required) {
  QuotedCsv csv;
  csv.file = path.filename().string();
  std::string data;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error(fmt::format("{}: cannot open {}", csv.file, path.string()));
    data.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const std::size_t size = data.size();
  std::size_t pos = 0, line = 1;
  bool have_header = false;
  auto fail = [&](std::size_t at_line, const std::string& what) {
    throw std::runtime_error(fmt::format("{}:{}: {}", csv.file, at_line, what));
  };
  while (pos < size) {
    const std::size_t record_line = line;
    std::vector<std::string> fields;
    bool blank = true;  // one empty unquoted field on its own line
    while (true) {
      std::string field;
      if (pos < size && data[pos] == '"') {
        blank = false;
        const std::size_t open_line = line;
        ++pos;
        while (true) {
          if (pos >= size) fail(open_line, "unterminated quoted field");
          const char c = data[pos];
          if (c == '"') {
            if (pos + 1 < size && data[pos + 1] == '"') {
              field += '"';
              pos += 2;
              continue;
            }
            ++pos;
            break;
          }
          if (c == '\n') ++line;
          field += c;
          ++pos;
        }
        if (pos < size && data[pos] == '\r' && (pos + 1 == size || data[pos + 1] == '\n')) ++pos;
        if (pos < size && data[pos] != ',' && data[pos] != '\n')
          fail(line,
               fmt::format("unexpected '{}' after a closing quote{}", data[pos],
                           line == open_line
                               ? std::string()
                               : fmt::format(" (of a field quoted from line {})", open_line)));
      } else {
        const std::size_t start = pos;
        while (pos < size && data[pos] != ',' && data[pos] != '\n') ++pos;
        std::string_view text(data.data() + start, pos - start);
        if (!text.empty() && text.back() == '\r' && (pos >= size || data[pos] == '\n'))
          text.remove_suffix(1);
        if (text.find('"') != std::string_view::npos)
          fail(line, fmt::format("quote inside an unquoted field '{}'", text));
        if (!text.empty()) blank = false;
        field.assign(text);
      }
      fields.push_back(std::move(field));
      if (pos < size && data[pos] == ',') {
        blank = false;
        ++pos;
        continue;
      }
      if (pos < size) {  // the line end
        ++pos;
        ++line;
      }
      break;
    }
    if (blank) continue;
    if (!have_header) {
      csv.header = std::move(fields);
      have_header = true;
      for (const std::string& name : required) csv.column(name);
      continue;
    }
    if (fields.size() != csv.header.size())
      fail(record_line, fmt::format("expected {} fields (as in the header), got {}",
                                    csv.header.size(), fields.size()));
    csv.rows.push_back({std::move(fields), record_line});
  }
  if (!have_header) fail(1, "empty file, no header row");
  return csv;
}

}  // namespace fleetform::plot::detail
