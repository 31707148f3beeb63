#include "plot/csv.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace fleetform::plot::detail {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

}  // namespace

CsvTable::CsvTable(const std::filesystem::path& path, const std::vector<std::string>& required)
    : file_(path.filename().string()) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open {}", file_, path.string()));
  std::ostringstream ss;
  ss << in.rdbuf();
  text_ = std::move(ss).str();

  std::size_t pos = 0;
  std::size_t line = 0;
  std::size_t ncols = 0;
  std::vector<std::size_t> begins, ends;
  while (pos < text_.size()) {
    std::size_t eol = text_.find('\n', pos);
    if (eol == std::string::npos) eol = text_.size();
    ++line;
    std::string_view row(text_.data() + pos, eol - pos);
    if (trim(row).empty()) {  // blank lines (e.g. a trailing newline) carry no data
      pos = eol + 1;
      continue;
    }
    begins.clear();
    ends.clear();
    std::size_t fpos = pos;
    while (true) {
      std::size_t comma = text_.find(',', fpos);
      std::size_t fend = (comma == std::string::npos || comma > eol) ? eol : comma;
      std::string_view f = trim(std::string_view(text_.data() + fpos, fend - fpos));
      std::size_t b = static_cast<std::size_t>(f.data() - text_.data());
      begins.push_back(b);
      ends.push_back(b + f.size());
      if (fend == eol) break;
      fpos = fend + 1;
    }
    if (header_.empty()) {
      for (std::size_t i = 0; i < begins.size(); ++i)
        header_.emplace_back(text_.substr(begins[i], ends[i] - begins[i]));
      ncols = header_.size();
    } else {
      if (begins.size() != ncols)
        throw std::runtime_error(fmt::format("{}:{}: expected {} fields (as in the header), got {}",
                                             file_, line, ncols, begins.size()));
      line_of_row_.push_back(line);
      field_begin_.insert(field_begin_.end(), begins.begin(), begins.end());
      field_end_.insert(field_end_.end(), ends.begin(), ends.end());
    }
    pos = eol + 1;
  }
  if (header_.empty())
    throw std::runtime_error(fmt::format("{}:1: empty file, no header row", file_));
  for (const auto& name : required) {
    bool found = false;
    for (const auto& h : header_) found = found || h == name;
    if (!found)
      throw std::runtime_error(fmt::format("{}:1: header has no column '{}'", file_, name));
  }
}

std::size_t CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < header_.size(); ++i)
    if (header_[i] == name) return i;
  throw std::runtime_error(fmt::format("{}:1: header has no column '{}'", file_, name));
}

std::string_view CsvTable::field(std::size_t row, std::size_t col) const {
  std::size_t k = row * header_.size() + col;
  return std::string_view(text_.data() + field_begin_[k], field_end_[k] - field_begin_[k]);
}

std::string CsvTable::where(std::size_t row) const {
  return fmt::format("{}:{}", file_, line_of_row_.at(row));
}

std::vector<double> CsvTable::numbers(const std::string& name) const {
  const std::size_t c = column(name);
  std::vector<double> out(rows());
  for (std::size_t r = 0; r < rows(); ++r) {
    std::string_view f = field(r, c);
    double v = 0.0;
    const char* first = f.data();
    if (!f.empty() && f.front() == '+') ++first;  // from_chars rejects a leading '+'
    auto [ptr, ec] = std::from_chars(first, f.data() + f.size(), v);
    if (f.empty() || ec != std::errc() || ptr != f.data() + f.size())
      throw std::runtime_error(
          fmt::format("{}: column '{}': '{}' is not a number", where(r), name, std::string(f)));
    out[r] = v;
  }
  return out;
}

std::vector<int> CsvTable::integers(const std::string& name) const {
  const std::vector<double> v = numbers(name);
  std::vector<int> out(v.size());
  for (std::size_t r = 0; r < v.size(); ++r) {
    if (!std::isfinite(v[r]) || v[r] != std::floor(v[r]) || std::fabs(v[r]) > 2e9)
      throw std::runtime_error(
          fmt::format("{}: column '{}': '{}' is not an integer", where(r), name, v[r]));
    out[r] = static_cast<int>(v[r]);
  }
  return out;
}

std::vector<std::string> CsvTable::strings(const std::string& name) const {
  const std::size_t c = column(name);
  std::vector<std::string> out(rows());
  for (std::size_t r = 0; r < rows(); ++r) out[r] = std::string(field(r, c));
  return out;
}

}  // namespace fleetform::plot::detail
