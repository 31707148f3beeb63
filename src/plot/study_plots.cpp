// Figures of a study folder (`fleetform sweep`, docs/outputs.md "Study figures"): every summarised
// metric against every parameter that takes more than one value. Numeric parameters: the mean and
// its 95 % interval per value (summary.csv), one line per combination of the other parameters.
// Categorical ones: grouped box plots of the `ok` runs (results.csv). Drawn with the run figures'
// kit (figure_kit.hpp) on the cairo devices; the same study gives the same bytes.
#include "fleetform/plot/study_plots.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

#include "plot/figure_kit.hpp"
#include "plot/figure_processes.hpp"
#include "plot/quoted_csv.hpp"

namespace fleetform::plot {

namespace fs = std::filesystem;
using namespace detail;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kWidthPx = 1200;
/// Box plots draw the individual runs as points up to this many runs per box.
constexpr std::size_t kMaxPointsPerBox = 200;

// Reading -----------------------------------------------------------------------------------------

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

/// A whole field as a double ("nan" and "inf" included, as from_chars reads them).
bool parse_number(std::string_view f, double& v) {
  f = trim(f);
  if (f.empty()) return false;
  const char* first = f.data();
  if (*first == '+') ++first;  // from_chars rejects a leading '+'
  const auto [ptr, ec] = std::from_chars(first, f.data() + f.size(), v);
  return ec == std::errc() && ptr == f.data() + f.size();
}

/// A number cell: empty means null (NaN).
double number_cell(const QuotedCsv& csv, std::size_t row, std::size_t col) {
  const std::string& f = csv.rows[row].fields[col];
  if (trim(f).empty()) return kNaN;
  double v = 0.0;
  if (!parse_number(f, v))
    throw std::runtime_error(
        fmt::format("{}: column '{}': '{}' is not a number", csv.where(row), csv.header[col], f));
  return v;
}

long long count_cell(const QuotedCsv& csv, std::size_t row, std::size_t col) {
  const double v = number_cell(csv, row, col);
  if (!std::isfinite(v) || v < 0 || v != std::floor(v) || v > 1e15)
    throw std::runtime_error(fmt::format("{}: column '{}': '{}' is not a count", csv.where(row),
                                         csv.header[col], csv.rows[row].fields[col]));
  return static_cast<long long>(v);
}

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const std::string& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

struct SummaryRow {
  std::vector<std::string> values;  // one per parameter (YAML text)
  std::string metric;
  long long n = 0, failed = 0;
  double mean = kNaN, ci95_low = kNaN, ci95_high = kNaN;
};

struct SummaryFile {
  std::vector<std::string> params;
  std::vector<std::string> metrics;  // in order of first appearance
  std::vector<SummaryRow> rows;
};

SummaryFile read_summary(const fs::path& path) {
  const QuotedCsv csv = read_quoted_csv(
      path, {"metric", "n", "failed", "mean", "std", "ci95_low", "ci95_high", "min", "max"});
  SummaryFile s;
  const std::size_t metric = csv.column("metric");
  s.params.assign(csv.header.begin(), csv.header.begin() + static_cast<std::ptrdiff_t>(metric));
  for (const std::string& p : s.params)
    if (trim(p).empty())
      throw std::runtime_error(fmt::format("{}:1: empty parameter column name", csv.file));
  const std::size_t n = csv.column("n"), failed = csv.column("failed"), mean = csv.column("mean"),
                    lo = csv.column("ci95_low"), hi = csv.column("ci95_high");
  std::set<std::string> seen;
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    const auto& f = csv.rows[r].fields;
    SummaryRow row;
    row.values.assign(f.begin(), f.begin() + static_cast<std::ptrdiff_t>(metric));
    row.metric = f[metric];
    if (trim(row.metric).empty())
      throw std::runtime_error(fmt::format("{}: empty metric name", csv.where(r)));
    row.n = count_cell(csv, r, n);
    row.failed = count_cell(csv, r, failed);
    row.mean = number_cell(csv, r, mean);
    row.ci95_low = number_cell(csv, r, lo);
    row.ci95_high = number_cell(csv, r, hi);
    if (seen.insert(row.metric).second) s.metrics.push_back(row.metric);
    s.rows.push_back(std::move(row));
  }
  return s;
}

struct ResultsFile {
  std::vector<std::vector<std::string>> values;    // per run, one per parameter
  std::vector<char> ok;                            // status == ok
  std::vector<std::string> metrics;                // metric column names
  std::vector<std::vector<double>> metric_values;  // per metric column, per run
};

ResultsFile read_results(const fs::path& path, const std::vector<std::string>& params,
                         const std::string& summary_name) {
  const QuotedCsv csv = read_quoted_csv(path, {"run", "seed", "status", "message", "wall_time_s"});
  const std::size_t seed = csv.column("seed"), status = csv.column("status"),
                    message = csv.column("message"), wall = csv.column("wall_time_s");
  if (status < seed || message != status + 1 || wall < message)
    throw std::runtime_error(fmt::format(
        "{}:1: expected the columns run, seed, <parameters>, status, message, <metrics>, "
        "wall_time_s",
        csv.file));
  const std::vector<std::string> own(csv.header.begin() + static_cast<std::ptrdiff_t>(seed + 1),
                                     csv.header.begin() + static_cast<std::ptrdiff_t>(status));
  if (own != params)
    throw std::runtime_error(fmt::format("{}:1: parameter columns '{}' differ from {}'s '{}'",
                                         csv.file, joined(own), summary_name, joined(params)));
  ResultsFile res;
  res.metrics.assign(csv.header.begin() + static_cast<std::ptrdiff_t>(message + 1),
                     csv.header.begin() + static_cast<std::ptrdiff_t>(wall));
  res.metric_values.assign(res.metrics.size(), std::vector<double>(csv.rows.size(), kNaN));
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    const auto& f = csv.rows[r].fields;
    const std::string& st = f[status];
    if (st != "ok" && st != "diverged" && st != "failed" && st != "stopped")
      throw std::runtime_error(fmt::format(
          "{}: unknown status '{}' (ok, diverged, failed or stopped)", csv.where(r), st));
    res.ok.push_back(st == "ok");
    res.values.emplace_back(f.begin() + static_cast<std::ptrdiff_t>(seed + 1),
                            f.begin() + static_cast<std::ptrdiff_t>(status));
    for (std::size_t m = 0; m < res.metrics.size(); ++m)
      res.metric_values[m][r] = number_cell(csv, r, message + 1 + m);
  }
  return res;
}

// Parameters --------------------------------------------------------------------------------------

struct ParamInfo {
  std::string key;
  std::vector<std::string> values;  // distinct texts, in order of first appearance
  bool numeric = true;              // every value is a (finite) number
  std::size_t distinct = 0;         // distinct numbers (numeric) or texts (categorical)
};

std::vector<ParamInfo> analyse_params(const SummaryFile& s) {
  std::vector<ParamInfo> out(s.params.size());
  for (std::size_t k = 0; k < s.params.size(); ++k) {
    ParamInfo& p = out[k];
    p.key = s.params[k];
    std::set<std::string> texts;
    std::set<double> numbers;
    for (const SummaryRow& r : s.rows) {
      const std::string& v = r.values[k];
      if (texts.insert(v).second) p.values.push_back(v);
      double x = 0.0;
      if (parse_number(v, x) && std::isfinite(x))
        numbers.insert(x);
      else
        p.numeric = false;
    }
    p.distinct = p.numeric ? numbers.size() : texts.size();
  }
  return out;
}

/// The values of the parameters other than `k`.
std::vector<std::string> others_of(const std::vector<std::string>& values, std::size_t k) {
  std::vector<std::string> o;
  for (std::size_t j = 0; j < values.size(); ++j)
    if (j != k) o.push_back(values[j]);
  return o;
}

/// "key = value, ..." of the other parameters, leaving out those held at one value.
std::string others_label(const std::vector<ParamInfo>& params, std::size_t k,
                         const std::vector<std::string>& others) {
  std::string out;
  for (std::size_t j = 0, o = 0; j < params.size(); ++j) {
    if (j == k) continue;
    const std::string& value = others[o++];
    if (params[j].values.size() < 2) continue;
    out += fmt::format("{}{} = {}", out.empty() ? "" : ", ", params[j].key, value);
  }
  return escape(out);
}

/// Index of `key` in `keys`, appended when new (first-appearance order).
std::size_t index_of(std::vector<std::vector<std::string>>& keys,
                     const std::vector<std::string>& key) {
  const auto it = std::find(keys.begin(), keys.end(), key);
  if (it != keys.end()) return static_cast<std::size_t>(it - keys.begin());
  keys.push_back(key);
  return keys.size() - 1;
}

std::string file_safe(const std::string& s) {
  std::string out = s;
  for (char& c : out) {
    const auto u = static_cast<unsigned char>(c);
    if (!(std::isalnum(u) && u < 128) && c != '.' && c != '_' && c != '-') c = '_';
  }
  return out;
}

std::string failed_suffix(long long failed) {
  if (failed <= 0) return "";
  return fmt::format(" ({} run{} failed)", failed, failed == 1 ? "" : "s");
}

// Layout and drawing ------------------------------------------------------------------------------

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool valid() const { return lo <= hi; }
  std::pair<double, double> padded(double frac) const {
    if (!valid()) return {0.0, 1.0};
    double span = hi - lo;
    if (span <= 0) span = std::max(std::fabs(hi), 1.0) * 0.1;
    return {lo - frac * span, hi + frac * span};
  }
};

/// Page and viewport: the axes on top, the legend in rows under the x label. PLplot scales the
/// character height with the mean of the page's width and height; `font_scale` undoes that, so
/// the text is as large as on the run figures' 0.6-aspect pages whatever the legend's length, and
/// the margins below are fixed numbers of character heights.
struct Layout {
  double aspect = 0.6;      // page height / width
  double font_scale = 1.0;  // for Page
  double vx0 = 0.12, vx1 = 0.97, vy0 = 0.15, vy1 = 0.9;
  double legend_offset_y = 0.0;  // in viewport heights, below the viewport
  int legend_columns = 1;
};

/// Chooses the legend's columns (by its longest text) and the page's aspect; a legend of more
/// than kMaxLegendRows rows is cut, its last entry (the explanation) kept, with a line saying how
/// many were left out.
Layout make_layout(std::vector<LegendEntry>& legend) {
  constexpr double kPlot = 0.48;      // viewport height, in page widths
  constexpr double kRefAspect = 0.6;  // the text is sized as on a page of this aspect
  constexpr double kChar = 0.01623 * (1.0 + kRefAspect);         // character height / page width
  constexpr double kTop = 2.4, kBottom = 4.0, kLegendPad = 0.6;  // in character heights
  constexpr double kRowPitch = 1.4;  // legend rows: text spacing 2.0 x text scale 0.7
  constexpr std::size_t kMaxLegendRows = 14, kMaxLegendText = 80;
  std::size_t longest = 0;
  for (const LegendEntry& e : legend) longest = std::max(longest, e.text.size());
  Layout L;
  L.legend_columns = longest <= 20 ? 3 : longest <= 34 ? 2 : 1;
  L.legend_columns = std::max(1, std::min<int>(L.legend_columns, static_cast<int>(legend.size())));
  const auto columns = static_cast<std::size_t>(L.legend_columns);
  for (LegendEntry& e : legend) {  // one column holds ~80 characters
    if (e.text.size() <= kMaxLegendText) continue;
    std::size_t cut = kMaxLegendText - 1;
    while (cut > 0 && (static_cast<unsigned char>(e.text[cut]) & 0xC0) == 0x80) --cut;
    std::size_t hashes = 0;  // keep escaped '#' ("##", see escape()) whole
    while (hashes < cut && e.text[cut - 1 - hashes] == '#') ++hashes;
    e.text = e.text.substr(0, cut - hashes % 2) + "…";
  }
  if (legend.size() > kMaxLegendRows * columns) {
    const std::size_t keep = kMaxLegendRows * columns - 2;
    const std::size_t left_out = legend.size() - 1 - keep;
    LegendEntry note = legend.back();
    legend.resize(keep);
    legend.push_back({LegendEntry::kLine, kBackground, 1, 1.0,
                      fmt::format("… and {} more (colours repeat)", left_out)});
    legend.push_back(std::move(note));
  }
  const std::size_t rows = (legend.size() + columns - 1) / columns;
  const double legend_chars =
      legend.empty() ? 0.0 : kRowPitch * static_cast<double>(rows) + kLegendPad;
  L.aspect = kPlot + kChar * (kTop + kBottom + legend_chars);
  L.font_scale = (1.0 + kRefAspect) / (1.0 + L.aspect);
  L.vy1 = 1.0 - kTop * kChar / L.aspect;
  L.vy0 = L.vy1 - kPlot / L.aspect;
  L.legend_offset_y = (kBottom - 0.1) * kChar / kPlot;
  return L;
}

/// Viewport, grid, frame, labels and title; the x axis is logarithmic (world x = log10 value)
/// when `log_x`, without numbers when not `x_numbers` (categories label their own positions).
void draw_frame(Page& page, const Layout& L, double x0, double x1, double y0, double y1,
                const std::string& xlabel, const std::string& ylabel, const std::string& title,
                bool log_x, bool x_numbers) {
  plstream& s = page.s();
  s.vpor(L.vx0, L.vx1, L.vy0, L.vy1);
  s.wind(x0, x1, y0, y1);
  s.syax(6, 0);
  s.sxax(6, 0);
  s.col0(kGrid);
  s.width(page.lw(1.0));
  s.box(x_numbers ? (log_x ? "gl" : "g") : "", 0.0, 0, "g", 0.0, 0);
  s.col0(kForeground);
  s.width(page.lw(1.5));
  s.box(x_numbers ? (log_x ? "bcnstl" : "bcnst") : "bc", 0.0, 0, "bcnstv", 0.0, 0);
  s.width(page.lw(1.0));
  s.mtex("b", 3.2, 0.5, 0.5, xlabel.c_str());
  s.mtex("l", 4.6, 0.5, 0.5, ylabel.c_str());
  s.mtex("t", 1.0, 0.5, 0.5, title.c_str());
}

void draw_legend_below(Page& page, const Layout& L, const std::vector<LegendEntry>& legend) {
  draw_legend(page, legend, PL_POSITION_OUTSIDE | PL_POSITION_BOTTOM, 0.0, L.legend_offset_y, 0.7,
              L.legend_columns);
}

/// Filled-disc markers at (x, y), skipping non-finite points.
void draw_markers(Page& page, const std::vector<double>& x, const std::vector<double>& y,
                  double scale) {
  std::vector<double> fx, fy;
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i)
    if (std::isfinite(x[i]) && std::isfinite(y[i])) {
      fx.push_back(x[i]);
      fy.push_back(y[i]);
    }
  if (fx.empty()) return;
  plstream& s = page.s();
  s.schr(0.0, 1.15 * page.font_scale() * scale);
  s.string(static_cast<PLINT>(fx.size()), fx.data(), fy.data(), "●");
  s.schr(0.0, 1.15 * page.font_scale());
}

// Numeric parameter: means with 95 % intervals ----------------------------------------------------

struct Series {
  std::string label;
  std::vector<double> x, mean, lo, hi;  // sorted by x; x in axis units (log10 when log_x)
};

struct LineFigure {
  std::string title, xlabel, ylabel;
  bool log_x = false;
  bool connect = true;  // false: one merged series of points (the others vary with x)
  std::vector<Series> series;
  double dodge = 0.0;  // horizontal spread of the series at one x (axis units)
  std::vector<LegendEntry> legend;
};

LineFigure line_figure(const SummaryFile& s, const std::vector<ParamInfo>& params, std::size_t k,
                       const std::string& metric) {
  LineFigure f;
  long long failed = 0;
  std::vector<std::vector<std::string>> keys;
  std::vector<std::vector<std::size_t>> members;
  bool all_positive = true;
  Range xr;
  for (std::size_t r = 0; r < s.rows.size(); ++r) {
    const SummaryRow& row = s.rows[r];
    if (row.metric != metric) continue;
    failed += row.failed;
    const std::size_t g = index_of(keys, others_of(row.values, k));
    if (members.size() < keys.size()) members.resize(keys.size());
    members[g].push_back(r);
    double x = 0.0;
    parse_number(row.values[k], x);
    all_positive = all_positive && x > 0;
    xr.add(x);
  }
  f.log_x = all_positive && xr.valid() && xr.hi / xr.lo >= 100.0;
  std::size_t most = 0;
  for (const auto& m : members) most = std::max(most, m.size());
  f.connect = most > 1 || members.size() == 1;
  if (!f.connect) {  // every other-parameter combination has one point: one series of them all
    std::vector<std::size_t> all;
    for (const auto& m : members) all.insert(all.end(), m.begin(), m.end());
    members.assign(1, all);
  }
  for (std::size_t g = 0; g < members.size(); ++g) {
    std::vector<std::pair<double, std::size_t>> order;
    for (std::size_t r : members[g]) {
      double x = 0.0;
      parse_number(s.rows[r].values[k], x);
      order.emplace_back(f.log_x ? std::log10(x) : x, r);
    }
    std::stable_sort(order.begin(), order.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    Series se;
    if (f.connect && keys.size() > 1) se.label = others_label(params, k, keys[g]);
    for (const auto& [x, r] : order) {
      se.x.push_back(x);
      se.mean.push_back(s.rows[r].mean);
      se.lo.push_back(s.rows[r].ci95_low);
      se.hi.push_back(s.rows[r].ci95_high);
    }
    f.series.push_back(std::move(se));
  }
  // Series at the same x are spread over 20 % of the smallest gap between values.
  if (f.series.size() > 1) {
    std::set<double> xs;
    for (const Series& se : f.series) xs.insert(se.x.begin(), se.x.end());
    double gap = std::numeric_limits<double>::infinity();
    for (auto it = xs.begin(); std::next(it) != xs.end(); ++it)
      gap = std::min(gap, *std::next(it) - *it);
    if (std::isfinite(gap)) f.dodge = 0.2 * gap;
  }
  f.title = escape(metric + failed_suffix(failed));
  f.xlabel = escape(params[k].key);
  f.ylabel = escape(metric);
  const int n = static_cast<int>(f.series.size());
  for (int j = 0; j < n && f.connect && n > 1; ++j)
    f.legend.push_back({LegendEntry::kLine, palette(j), 1 + (j / kPaletteSize) % 8, 1.6,
                        f.series[static_cast<std::size_t>(j)].label});
  f.legend.push_back(
      {LegendEntry::kSymbol, n > 1 ? kForeground : palette(0), 1, 1.0,
       f.connect ? "mean, bars: 95 % CI of the mean"
                 : "mean per combination (the other parameters vary with it), bars: 95 % CI",
       "●", 0.9});
  return f;
}

void draw_line_figure(Page& page, const LineFigure& f, const Layout& L) {
  plstream& s = page.s();
  const std::size_t n = f.series.size();
  auto offset = [&](std::size_t j) {
    return n > 1 ? (static_cast<double>(j) / static_cast<double>(n - 1) - 0.5) * f.dodge : 0.0;
  };
  Range xr, yr;
  for (std::size_t j = 0; j < n; ++j) {
    const Series& se = f.series[j];
    for (std::size_t i = 0; i < se.x.size(); ++i) {
      xr.add(se.x[i] + offset(j));
      yr.add(se.mean[i]);
      if (std::isfinite(se.lo[i]) && std::isfinite(se.hi[i])) {
        yr.add(se.lo[i]);
        yr.add(se.hi[i]);
      }
    }
  }
  const auto [x0, x1] = xr.padded(0.06);
  const auto [y0, y1] = yr.padded(0.08);
  draw_frame(page, L, x0, x1, y0, y1, f.xlabel, f.ylabel, f.title, f.log_x, true);
  const double cap = 0.006 * (x1 - x0);
  for (std::size_t j = 0; j < n; ++j) {
    const Series& se = f.series[j];
    const int color = palette(static_cast<int>(j));
    std::vector<double> x(se.x.size());
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = se.x[i] + offset(j);
    s.col0(color);
    if (f.connect) {
      s.lsty(1 + static_cast<int>(j / kPaletteSize) % 8);
      s.width(page.lw(1.6));
      draw_line(s, x, se.mean);
    }
    s.lsty(1);
    s.width(page.lw(1.3));
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double lo = se.lo[i], hi = se.hi[i];
      if (!std::isfinite(lo) || !std::isfinite(hi)) continue;  // n < 2: no interval
      s.join(x[i], lo, x[i], hi);
      s.join(x[i] - cap, lo, x[i] + cap, lo);
      s.join(x[i] - cap, hi, x[i] + cap, hi);
    }
    draw_markers(page, x, se.mean, 0.75);
  }
  draw_legend_below(page, L, f.legend);
}

// Categorical parameter: box plots of the runs ----------------------------------------------------

struct Box {
  std::size_t category = 0, group = 0;
  std::vector<double> values;  // sorted
};

struct BoxFigure {
  std::string title, xlabel, ylabel;
  std::vector<std::string> categories;  // escaped labels
  std::size_t groups = 1;
  std::vector<Box> boxes;
  std::vector<LegendEntry> legend;
};

/// Quantile q of sorted values, linear between order statistics (numpy's default, "type 7").
double quantile(const std::vector<double>& v, double q) {
  const double h = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(h));
  if (i + 1 >= v.size()) return v.back();
  return v[i] + (h - static_cast<double>(i)) * (v[i + 1] - v[i]);
}

BoxFigure box_figure(const SummaryFile& s, const ResultsFile& res,
                     const std::vector<ParamInfo>& params, std::size_t k,
                     const std::string& metric) {
  BoxFigure f;
  long long failed = 0;
  std::vector<std::string> categories = params[k].values;
  std::vector<std::vector<std::string>> groups;
  for (const SummaryRow& row : s.rows) {
    if (row.metric != metric) continue;
    failed += row.failed;
    index_of(groups, others_of(row.values, k));
  }
  const auto m = std::find(res.metrics.begin(), res.metrics.end(), metric);
  if (m == res.metrics.end())
    throw std::runtime_error(fmt::format("results.csv:1: header has no column '{}'", metric));
  const std::vector<double>& values =
      res.metric_values[static_cast<std::size_t>(m - res.metrics.begin())];
  std::map<std::pair<std::size_t, std::size_t>, std::vector<double>> cells;
  for (std::size_t r = 0; r < res.values.size(); ++r) {
    if (!res.ok[r] || !std::isfinite(values[r])) continue;
    const std::string& c = res.values[r][k];
    auto ci = std::find(categories.begin(), categories.end(), c);
    if (ci == categories.end()) ci = categories.insert(categories.end(), c);
    const std::size_t g = index_of(groups, others_of(res.values[r], k));
    cells[{static_cast<std::size_t>(ci - categories.begin()), g}].push_back(values[r]);
  }
  // Side-by-side boxes only when some category has runs in several groups; otherwise the other
  // parameters vary with this one (zip, random) and one box per category says it all.
  std::map<std::size_t, std::size_t> groups_per_category;
  for (const auto& [key, v] : cells) ++groups_per_category[key.first];
  bool side_by_side = false;
  for (const auto& [c, count] : groups_per_category) side_by_side = side_by_side || count > 1;
  f.groups = side_by_side ? groups.size() : 1;
  for (auto& [key, v] : cells) {
    std::sort(v.begin(), v.end());
    f.boxes.push_back({key.first, side_by_side ? key.second : 0, std::move(v)});
  }
  for (const std::string& c : categories) f.categories.push_back(escape(c));
  f.title = escape(metric + failed_suffix(failed));
  f.xlabel = escape(params[k].key);
  f.ylabel = escape(metric);
  if (side_by_side)
    for (std::size_t g = 0; g < groups.size(); ++g)
      f.legend.push_back({LegendEntry::kBox, palette(static_cast<int>(g)), 1, 1.0,
                          others_label(params, k, groups[g])});
  else
    f.legend.push_back({LegendEntry::kBox, palette(0), 1, 1.0, "ok runs: quartiles"});
  f.legend.push_back({LegendEntry::kLine, kForeground, 1, 2.4, "line: median, whiskers: min–max"});
  return f;
}

void draw_box_figure(Page& page, const BoxFigure& f, const Layout& L) {
  plstream& s = page.s();
  Range yr;
  for (const Box& b : f.boxes) {
    yr.add(b.values.front());
    yr.add(b.values.back());
  }
  const auto [y0, y1] = yr.padded(0.08);
  const double nc = static_cast<double>(f.categories.size());
  draw_frame(page, L, -0.5, nc - 0.5, y0, y1, f.xlabel, f.ylabel, f.title, false, false);
  // Category ticks and labels.
  s.col0(kForeground);
  s.width(page.lw(1.5));
  const double tick = 0.015 * (y1 - y0);
  for (std::size_t c = 0; c < f.categories.size(); ++c) {
    const double x = static_cast<double>(c);
    s.join(x, y0, x, y0 + tick);
    s.mtex("b", 1.4, (x + 0.5) / nc, 0.5, f.categories[c].c_str());
  }
  const double slot = 0.8 / static_cast<double>(f.groups);
  const double half = 0.35 * slot;
  for (const Box& b : f.boxes) {
    const int color = palette(static_cast<int>(b.group));
    const double xc =
        static_cast<double>(b.category) +
        (static_cast<double>(b.group) - 0.5 * static_cast<double>(f.groups - 1)) * slot;
    const double q1 = quantile(b.values, 0.25), med = quantile(b.values, 0.5),
                 q3 = quantile(b.values, 0.75);
    double bx[5] = {xc - half, xc + half, xc + half, xc - half, xc - half};
    double by[5] = {q1, q1, q3, q3, q1};
    s.col0(translucent(color));
    if (q3 > q1) s.fill(4, bx, by);
    s.col0(color);
    s.width(page.lw(1.4));
    s.line(5, bx, by);
    s.join(xc, q3, xc, b.values.back());
    s.join(xc, q1, xc, b.values.front());
    s.join(xc - 0.5 * half, b.values.back(), xc + 0.5 * half, b.values.back());
    s.join(xc - 0.5 * half, b.values.front(), xc + 0.5 * half, b.values.front());
    if (b.values.size() <= kMaxPointsPerBox) {
      // Spread horizontally by a fixed low-discrepancy sequence (deterministic).
      std::vector<double> px(b.values.size());
      for (std::size_t i = 0; i < px.size(); ++i) {
        const double u = std::fmod(0.5 + 0.6180339887498949 * static_cast<double>(i), 1.0);
        px[i] = xc + (u - 0.5) * 1.2 * half;
      }
      s.col0(color);
      draw_markers(page, px, b.values, 0.45);
    }
    s.col0(kForeground);
    s.width(page.lw(2.4));
    s.join(xc - half, med, xc + half, med);
  }
  draw_legend_below(page, L, f.legend);
}

// Output ------------------------------------------------------------------------------------------

template <class Draw>
void write_figure(const fs::path& dir, const std::string& base, const Layout& L, const Draw& draw,
                  std::vector<fs::path>& written) {
  fs::create_directories(dir);
  const int h = static_cast<int>(std::lround(kWidthPx * L.aspect));
  const fs::path png = dir / (base + ".png"), svg = dir / (base + ".svg");
  {
    Page page(png, "pngcairo", kWidthPx, h, L.font_scale);
    draw(page);
  }
  written.push_back(png);
  {
    Page page(svg, "svgcairo", kWidthPx, h, L.font_scale);
    draw(page);
  }
  renumber_svg_surfaces(svg);
  written.push_back(svg);
}

}  // namespace

std::vector<fs::path> render_study_plots(const fs::path& study_dir, int jobs) {
  if (jobs < 0) {
    throw std::invalid_argument("render_study_plots: jobs must be >= 0 (0 = every core), got " +
                                std::to_string(jobs));
  }
  const fs::path summary_path = study_dir / "summary.csv";
  const SummaryFile summary = read_summary(summary_path);
  std::vector<fs::path> written;
  if (summary.params.empty()) return written;  // seeds only: nothing to plot against
  const ResultsFile results =
      read_results(study_dir / "results.csv", summary.params, summary_path.filename().string());
  const std::vector<ParamInfo> params = analyse_params(summary);
  const fs::path out = study_dir / "plots";
  // Every figure's data first (cheap), then the drawing (most of the time), shared out.
  struct Task {
    std::string base;
    std::optional<LineFigure> line;
    std::optional<BoxFigure> box;
    Layout layout;
  };
  std::vector<Task> tasks;
  std::set<std::string> used;
  for (const std::string& metric : summary.metrics) {
    const bool any_finite =
        std::any_of(summary.rows.begin(), summary.rows.end(),
                    [&](const auto& r) { return r.metric == metric && std::isfinite(r.mean); });
    if (!any_finite) continue;
    for (std::size_t k = 0; k < params.size(); ++k) {
      if (params[k].distinct < 2) continue;  // a single value: nothing to plot against
      std::string base = file_safe(metric) + "__" + file_safe(params[k].key);
      for (int dup = 2; !used.insert(base).second; ++dup)
        base = file_safe(metric) + "__" + file_safe(params[k].key) + "_" + std::to_string(dup);
      Task task;
      task.base = base;
      if (params[k].numeric) {
        task.line = line_figure(summary, params, k, metric);
        task.layout = make_layout(task.line->legend);
      } else {
        task.box = box_figure(summary, results, params, k, metric);
        if (task.box->boxes.empty()) continue;  // no ok run has a value
        task.layout = make_layout(task.box->legend);
      }
      tasks.push_back(std::move(task));
    }
  }
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  draw_in_processes(tasks.size(), jobs == 0 ? static_cast<int>(cores) : jobs, [&](std::size_t i) {
    const Task& t = tasks[i];
    std::vector<fs::path> files;
    write_figure(
        out, t.base, t.layout,
        [&](Page& page) {
          if (t.line) {
            draw_line_figure(page, *t.line, t.layout);
          } else {
            draw_box_figure(page, *t.box, t.layout);
          }
        },
        files);
  });
  for (const Task& t : tasks) {
    written.push_back(out / (t.base + ".png"));
    written.push_back(out / (t.base + ".svg"));
  }
  return written;
}

}  // namespace fleetform::plot
