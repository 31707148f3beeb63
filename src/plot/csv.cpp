#include "plot/csv.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace fleetform::plot::detail {

namespace {

/// A read-only view of a whole file: memory-mapped (no copy, no zero-filling of a buffer).
class MappedFile {
 public:
  MappedFile(const std::filesystem::path& path, const std::string& name) {
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) throw std::runtime_error(fmt::format("{}: cannot open {}", name, path.string()));
    struct stat st {};
    if (::fstat(fd_, &st) != 0) {
      ::close(fd_);
      throw std::runtime_error(fmt::format("{}: cannot stat {}", name, path.string()));
    }
    size_ = static_cast<std::size_t>(st.st_size);
    if (size_ == 0) return;
    void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd_, 0);
    if (p == MAP_FAILED) {
      ::close(fd_);
      throw std::runtime_error(fmt::format("{}: cannot map {}", name, path.string()));
    }
    ::madvise(p, size_, MADV_SEQUENTIAL);
    data_ = static_cast<const char*>(p);
  }
  ~MappedFile() {
    if (data_ != nullptr) ::munmap(const_cast<char*>(data_), size_);
    if (fd_ >= 0) ::close(fd_);
  }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  std::string_view view() const { return {data_ != nullptr ? data_ : "", size_}; }

 private:
  int fd_ = -1;
  const char* data_ = nullptr;
  std::size_t size_ = 0;
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

std::size_t count_lines(std::string_view data) {
  std::size_t n = 0;
  const char* p = data.data();
  const char* end = p + data.size();
  while ((p = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)))) !=
         nullptr) {
    ++n;
    ++p;
  }
  return n + 1;
}

bool parse_number(std::string_view f, double& v) {
  if (f.empty()) return false;
  const char* first = f.data();
  if (*first == '+') ++first;  // from_chars rejects a leading '+'
  const auto [ptr, ec] = std::from_chars(first, f.data() + f.size(), v);
  return ec == std::errc() && ptr == f.data() + f.size();
}

/// Throws "<file>:<line>: ..." unless `names` are exactly the schema's columns, in order.
void check_header(const std::vector<std::string_view>& names, const Schema& schema,
                  const std::string& file, std::size_t line) {
  const std::size_t n = schema.columns.size();
  for (std::size_t c = 0; c < std::min(names.size(), n); ++c) {
    if (names[c] != schema.columns[c].name)
      throw std::runtime_error(
          fmt::format("{}:{}: header column {} is '{}' where the run-folder schema has '{}' "
                      "(expected header: {})",
                      file, line, c + 1, names[c], schema.columns[c].name, schema.header()));
  }
  if (names.size() != n)
    throw std::runtime_error(fmt::format(
        "{}:{}: header has {} columns where the run-folder schema has {} (expected header: {})",
        file, line, names.size(), n, schema.header()));
}

}  // namespace

void scan_csv(const std::filesystem::path& path, const Schema& schema,
              const std::vector<std::string>& numeric, const std::vector<std::string>& text,
              CsvSink& sink) {
  const std::string file = path.filename().string();
  const MappedFile mapped(path, file);
  const std::string_view data = mapped.view();
  // For each header column: -1 ignored, 2k numeric column k, 2k+1 text column k.
  std::vector<int> role;
  std::size_t ncols = 0;
  std::vector<double> numbers(numeric.size());
  std::vector<std::string_view> texts(text.size());
  std::vector<std::string> unquoted;  // the quoted fields of the current row, unescaped
  std::size_t pos = 0, line = 0;
  while (pos < data.size()) {
    std::size_t eol = data.find('\n', pos);
    if (eol == std::string_view::npos) eol = data.size();
    ++line;
    const std::string_view row = data.substr(pos, eol - pos);
    pos = eol + 1;
    if (trim(row).empty()) continue;  // blank lines (e.g. a trailing newline) carry no data
    if (role.empty()) {               // header
      std::vector<std::string_view> names;
      for (std::size_t b = 0;;) {
        const std::size_t comma = row.find(',', b);
        names.push_back(
            trim(row.substr(b, comma == std::string_view::npos ? row.npos : comma - b)));
        if (comma == std::string_view::npos) break;
        b = comma + 1;
      }
      check_header(names, schema, file, line);
      ncols = names.size();
      role.assign(ncols, -1);
      unquoted.assign(ncols + 1, std::string());  // one per column, and one for extra fields
      auto find = [&](const std::string& name) -> std::size_t {
        if (!schema.has(name))
          throw std::logic_error(
              fmt::format("{}: the run-folder schema has no column '{}'", file, name));
        return schema.index(name);
      };
      for (std::size_t k = 0; k < numeric.size(); ++k)
        role[find(numeric[k])] = static_cast<int>(2 * k);
      for (std::size_t k = 0; k < text.size(); ++k)
        role[find(text[k])] = static_cast<int>(2 * k + 1);
      sink.begin(count_lines(data.substr(pos)));
      continue;
    }
    // Fields are walked in place, one character pass per row (no memchr per field); only the
    // requested ones are parsed.
    const char* p = row.data();
    const char* const end = p + row.size();
    std::size_t c = 0;
    while (true) {
      const char* const start = p;
      if (p != end && *p == '"') {
        // A quoted text (RFC 4180, as io::CsvRows writes a text with a comma or a quote).
        std::string& text_field = unquoted[std::min(c, unquoted.size() - 1)];
        text_field.clear();
        for (++p;; ++p) {
          if (p == end) {
            throw std::runtime_error(
                fmt::format("{}:{}: field {}: a quoted field is not closed", file, line, c + 1));
          }
          if (*p == '"') {
            if (p + 1 == end || p[1] != '"') break;
            ++p;  // a doubled quote is one quote
          }
          text_field.push_back(*p);
        }
        ++p;  // the closing quote
        if (p != end && *p != ',') {
          throw std::runtime_error(
              fmt::format("{}:{}: field {}: text after the closing quote of a quoted field", file,
                          line, c + 1));
        }
        if (c < ncols && role[c] >= 0) {
          const auto k = static_cast<std::size_t>(role[c] / 2);
          if (role[c] % 2 == 1) {
            texts[k] = text_field;
          } else {
            throw std::runtime_error(fmt::format("{}:{}: column '{}': '{}' is not a number", file,
                                                 line, numeric[k], text_field));
          }
        }
        ++c;
        if (p == end) break;
        ++p;  // the comma
        continue;
      }
      while (p != end && *p != ',') ++p;
      if (c < ncols && role[c] >= 0) {
        const std::string_view f =
            trim(std::string_view(start, static_cast<std::size_t>(p - start)));
        const auto k = static_cast<std::size_t>(role[c] / 2);
        if (role[c] % 2 == 1) {
          texts[k] = f;
        } else if (!parse_number(f, numbers[k])) {
          throw std::runtime_error(
              fmt::format("{}:{}: column '{}': '{}' is not a number", file, line, numeric[k], f));
        }
      }
      ++c;
      if (p == end) break;
      ++p;  // the comma
    }
    if (c != ncols)
      throw std::runtime_error(fmt::format("{}:{}: expected {} fields (as in the header), got {}",
                                           file, line, ncols, c));
    sink.row(CsvRow{numbers.data(), texts.data(), line});
  }
  if (role.empty()) throw std::runtime_error(fmt::format("{}:1: empty file, no header row", file));
}

CsvTable::CsvTable(const std::filesystem::path& path, const Schema& schema,
                   const std::vector<std::string>& numeric, const std::vector<std::string>& text)
    : file_(path.filename().string()), numeric_names_(numeric), text_names_(text) {
  numeric_.resize(numeric.size());
  text_.resize(text.size());
  struct Sink : CsvSink {
    CsvTable* t;
    explicit Sink(CsvTable* table) : t(table) {}
    void begin(std::size_t max_rows) override {
      for (auto& col : t->numeric_) col.reserve(max_rows);
      t->line_of_row_.reserve(max_rows);
    }
    void row(const CsvRow& r) override {
      for (std::size_t k = 0; k < t->numeric_.size(); ++k) t->numeric_[k].push_back(r.numbers[k]);
      for (std::size_t k = 0; k < t->text_.size(); ++k) t->text_[k].emplace_back(r.texts[k]);
      t->line_of_row_.push_back(r.line);
    }
  } sink(this);
  scan_csv(path, schema, numeric, text, sink);
}

namespace {

std::vector<std::string> columns_of(const Schema& schema, bool text) {
  std::vector<std::string> names;
  for (const io::run_folder::Column& c : schema.columns)
    if ((c.type == io::run_folder::ColumnType::text) == text) names.emplace_back(c.name);
  return names;
}

}  // namespace

CsvTable::CsvTable(const std::filesystem::path& path, const Schema& schema)
    : CsvTable(path, schema, columns_of(schema, false), columns_of(schema, true)) {}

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

int checked_integer(double v, const std::string& file, std::size_t line, const char* column) {
  if (!std::isfinite(v) || v != std::floor(v) || std::fabs(v) > 2e9)
    throw std::runtime_error(
        fmt::format("{}:{}: column '{}': '{}' is not an integer", file, line, column, v));
  return static_cast<int>(v);
}

std::vector<int> CsvTable::integers(const std::string& name) const {
  const std::vector<double>& v = numbers(name);
  std::vector<int> out(v.size());
  for (std::size_t r = 0; r < v.size(); ++r)
    out[r] = checked_integer(v[r], file_, line_of_row_[r], name.c_str());
  return out;
}

}  // namespace fleetform::plot::detail
