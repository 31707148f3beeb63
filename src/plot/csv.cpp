#include "plot/csv.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string_view>

namespace fleetform::plot::detail {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

std::string read_all(const std::filesystem::path& path, const std::string& name) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) throw std::runtime_error(fmt::format("{}: cannot open {}", name, path.string()));
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  std::string text;
  if (!ec) {
    text.resize(static_cast<std::size_t>(size));
    text.resize(std::fread(text.data(), 1, text.size(), f.get()));
  }
  char buf[1 << 16];  // whatever is beyond the size seen (or all of it if file_size failed)
  std::size_t got = 0;
  while ((got = std::fread(buf, 1, sizeof buf, f.get())) > 0) text.append(buf, got);
  return text;
}

}  // namespace

CsvTable::CsvTable(const std::filesystem::path& path, const std::vector<std::string>& numeric,
                   const std::vector<std::string>& text)
    : file_(path.filename().string()), numeric_names_(numeric), text_names_(text) {
  const std::string data = read_all(path, file_);
  // For each header column: -1 ignored, 2k numeric column k, 2k+1 text column k.
  std::vector<int> role;
  std::size_t ncols = 0;
  std::size_t pos = 0, line = 0;
  std::vector<std::string_view> fields;
  numeric_.resize(numeric.size());
  text_.resize(text.size());
  const auto lines = static_cast<std::size_t>(std::count(data.begin(), data.end(), '\n')) + 1;
  for (auto& col : numeric_) col.reserve(lines);
  line_of_row_.reserve(lines);
  while (pos < data.size()) {
    std::size_t eol = data.find('\n', pos);
    if (eol == std::string::npos) eol = data.size();
    ++line;
    const std::string_view row(data.data() + pos, eol - pos);
    pos = eol + 1;
    if (trim(row).empty()) continue;  // blank lines (e.g. a trailing newline) carry no data
    fields.clear();
    std::size_t b = 0;
    while (true) {
      const std::size_t comma = row.find(',', b);
      fields.push_back(trim(row.substr(b, comma == std::string_view::npos ? row.npos : comma - b)));
      if (comma == std::string_view::npos) break;
      b = comma + 1;
    }
    if (role.empty()) {  // header
      ncols = fields.size();
      role.assign(ncols, -1);
      auto find = [&](const std::string& name) -> std::size_t {
        for (std::size_t c = 0; c < ncols; ++c)
          if (fields[c] == name) return c;
        throw std::runtime_error(
            fmt::format("{}:{}: header has no column '{}'", file_, line, name));
      };
      for (std::size_t k = 0; k < numeric.size(); ++k)
        role[find(numeric[k])] = static_cast<int>(2 * k);
      for (std::size_t k = 0; k < text.size(); ++k)
        role[find(text[k])] = static_cast<int>(2 * k + 1);
      continue;
    }
    if (fields.size() != ncols)
      throw std::runtime_error(fmt::format("{}:{}: expected {} fields (as in the header), got {}",
                                           file_, line, ncols, fields.size()));
    for (std::size_t c = 0; c < ncols; ++c) {
      if (role[c] < 0) continue;
      const std::string_view f = fields[c];
      if (role[c] % 2 == 1) {
        text_[static_cast<std::size_t>(role[c] / 2)].emplace_back(f);
        continue;
      }
      double v = 0.0;
      const char* first = f.data();
      if (!f.empty() && f.front() == '+') ++first;  // from_chars rejects a leading '+'
      const auto [ptr, ec] = std::from_chars(first, f.data() + f.size(), v);
      if (f.empty() || ec != std::errc() || ptr != f.data() + f.size())
        throw std::runtime_error(fmt::format("{}:{}: column '{}': '{}' is not a number", file_,
                                             line, numeric[static_cast<std::size_t>(role[c] / 2)],
                                             f));
      numeric_[static_cast<std::size_t>(role[c] / 2)].push_back(v);
    }
    line_of_row_.push_back(line);
  }
  if (role.empty()) throw std::runtime_error(fmt::format("{}:1: empty file, no header row", file_));
}

const std::vector<double>& CsvTable::numbers(const std::string& name) const {
  for (std::size_t k = 0; k < numeric_names_.size(); ++k)
    if (numeric_names_[k] == name) return numeric_[k];
  throw std::logic_error(fmt::format("{}: column '{}' was not requested as numeric", file_, name));
}

const std::vector<std::string>& CsvTable::strings(const std::string& name) const {
  for (std::size_t k = 0; k < text_names_.size(); ++k)
    if (text_names_[k] == name) return text_[k];
  throw std::logic_error(fmt::format("{}: column '{}' was not requested as text", file_, name));
}

std::string CsvTable::where(std::size_t row) const {
  return fmt::format("{}:{}", file_, line_of_row_.at(row));
}

std::vector<int> CsvTable::integers(const std::string& name) const {
  const std::vector<double>& v = numbers(name);
  std::vector<int> out(v.size());
  for (std::size_t r = 0; r < v.size(); ++r) {
    if (!std::isfinite(v[r]) || v[r] != std::floor(v[r]) || std::fabs(v[r]) > 2e9)
      throw std::runtime_error(
          fmt::format("{}: column '{}': '{}' is not an integer", where(r), name, v[r]));
    out[r] = static_cast<int>(v[r]);
  }
  return out;
}

}  // namespace fleetform::plot::detail
