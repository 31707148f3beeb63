#include "plot/figure_kit.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <stdexcept>
#include <string>

namespace fleetform::plot::detail {

namespace {

struct Rgb {
  int r, g, b;
};

// Fixed colours, then 20 series colours: Tableau 10 followed by 10 darker hues, ordered so that
// neighbouring indices differ strongly (robots 0..19 stay distinguishable).
constexpr Rgb kColors[kPalette0 + kPaletteSize] = {
    {255, 255, 255},  // background
    {0, 0, 0},        // foreground
    {225, 225, 225},  // grid
    {190, 190, 190},  // obstacle fill
    {110, 110, 110},  // obstacle edge
    {40, 40, 40},     // true landmark
    {200, 0, 120},    // SLAM estimate
    {230, 60, 60},    // band
    {60, 60, 230},    // band 2
    {70, 70, 70},     // formation polygon
    {170, 170, 170},  // formation polygon, early snapshot
    {0, 0, 0},        // marker
    {31, 119, 180},  {255, 127, 14},  {44, 160, 44},   {214, 39, 40},  {148, 103, 189},
    {140, 86, 75},   {227, 119, 194}, {127, 127, 127}, {188, 189, 34}, {23, 190, 207},
    {8, 48, 107},    {166, 54, 3},    {0, 90, 30},     {120, 0, 20},   {70, 0, 130},
    {90, 50, 30},    {150, 0, 90},    {40, 40, 40},    {100, 100, 0},  {0, 100, 110},
};

}  // namespace

void color_rgb(int index, int& r, int& g, int& b) {
  const Rgb c = kColors[std::clamp(index, 0, kPalette0 + kPaletteSize - 1)];
  r = c.r;
  g = c.g;
  b = c.b;
}

void require_device(const char* device) {
  static std::vector<std::string> names;
  if (names.empty()) {
    // gFileDevs fills caller-owned arrays; *n is their capacity on input, the count on output.
    std::vector<const char*> menu(256, nullptr), devs(256, nullptr);
    const char** pm = menu.data();
    const char** pd = devs.data();
    int n = static_cast<int>(menu.size());
    plstream probe;  // gFileDevs is a stream method; this stream is never initialised
    probe.gFileDevs(&pm, &pd, &n);
    for (int i = 0; i < n; ++i)
      if (pd[i] != nullptr) names.emplace_back(pd[i]);
  }
  if (std::find(names.begin(), names.end(), device) == names.end())
    throw std::runtime_error(fmt::format(
        "PLplot has no '{}' device (install the PLplot cairo driver, plplot-driver-cairo)",
        device));
}

Page::Page(const std::filesystem::path& file, const char* device, int width_px, int height_px,
           double font_scale)
    : pls_(nullptr), width_px_(width_px), font_scale_(font_scale) {
  require_device(device);
  pls_ = new plstream();
  plstream& s = *pls_;
  s.sdev(device);
  s.sfnam(file.string().c_str());
  s.spage(0.0, 0.0, width_px, height_px, 0, 0);
  s.scmap0n(kColorCount);
  for (int i = 0; i < kPalette0 + kPaletteSize; ++i)
    s.scol0(i, kColors[i].r, kColors[i].g, kColors[i].b);
  for (int i = 0; i < kPaletteSize; ++i) {
    const Rgb& c = kColors[kPalette0 + i];
    s.scol0a(kAlpha0 + i, c.r, c.g, c.b, 0.28);
  }
  s.scol0(kFault, kFaultRgb[0], kFaultRgb[1], kFaultRgb[2]);
  s.scol0(kOutage, kOutageRgb[0], kOutageRgb[1], kOutageRgb[2]);
  s.scol0(kMapUnknown, kMapUnknownRgb[0], kMapUnknownRgb[1], kMapUnknownRgb[2]);
  s.scol0(kMapOccupied, kMapOccupiedRgb[0], kMapOccupiedRgb[1], kMapOccupiedRgb[2]);
  s.scolbg(255, 255, 255);
  s.init();
  // Character height: about 1/45 of the page width, i.e. ~8 pt when the figure is printed at a
  // paper column's width (3.5 in).
  s.schr(0.0, 1.15 * font_scale);
  s.col0(kForeground);
  s.adv(0);
}

Page::~Page() {
  delete pls_;
}  // ~plstream ends the stream and closes the file

void draw_legend(Page& page, const std::vector<LegendEntry>& entries, int position, double x,
                 double y, double text_scale, int ncolumn) {
  if (entries.empty()) return;
  plstream& s = page.s();
  const auto n = static_cast<PLINT>(entries.size());
  std::vector<PLINT> opt(n), text_colors(n, kForeground), box_colors(n), box_patterns(n, 0),
      line_colors(n), line_styles(n), symbol_colors(n), symbol_numbers(n, 1);
  std::vector<PLFLT> box_scales(n, 0.8), box_line_widths(n, 1.0), line_widths(n), symbol_scales(n);
  std::vector<const char*> text(n), symbols(n);
  for (PLINT i = 0; i < n; ++i) {
    const LegendEntry& e = entries[i];
    opt[i] = e.kind == LegendEntry::kLine     ? PL_LEGEND_LINE
             : e.kind == LegendEntry::kSymbol ? PL_LEGEND_SYMBOL
                                              : PL_LEGEND_COLOR_BOX;
    box_colors[i] = line_colors[i] = symbol_colors[i] = e.color;
    line_styles[i] = e.style;
    line_widths[i] = page.lw(e.width);
    symbol_scales[i] = e.symbol_scale;
    text[i] = e.text.c_str();
    symbols[i] = e.symbol.c_str();
  }
  const PLINT nrow = (n + ncolumn - 1) / ncolumn;
  PLFLT w = 0.0, h = 0.0;
  s.legend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, position, x, y, 0.05, kBackground,
           kForeground, 1, nrow, ncolumn, n, opt.data(), 0.6, text_scale, 2.0, 0.0,
           text_colors.data(), text.data(), box_colors.data(), box_patterns.data(),
           box_scales.data(), box_line_widths.data(), line_colors.data(), line_styles.data(),
           line_widths.data(), symbol_colors.data(), symbol_scales.data(), symbol_numbers.data(),
           symbols.data());
  s.lsty(1);
}

void draw_line(plstream& s, const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = std::min(x.size(), y.size());
  std::size_t i = 0;
  while (i < n) {
    while (i < n && !(std::isfinite(x[i]) && std::isfinite(y[i]))) ++i;
    std::size_t j = i;
    while (j < n && std::isfinite(x[j]) && std::isfinite(y[j])) ++j;
    if (j - i >= 2) s.line(static_cast<PLINT>(j - i), x.data() + i, y.data() + i);
    i = j;
  }
}

void draw_axes(Page& page, double vx0, double vx1, double vy0, double vy1, double x0, double x1,
               double y0, double y1, const std::string& xlabel, const std::string& ylabel,
               const std::string& title, bool log_y, bool x_numbers) {
  plstream& s = page.s();
  s.vpor(vx0, vx1, vy0, vy1);
  s.wind(x0, x1, y0, y1);
  s.syax(6, 0);  // plain numbers up to 6 digits instead of a separate "(x10^n)" label
  s.sxax(6, 0);
  s.col0(kGrid);
  s.width(page.lw(1.0));
  s.box("g", 0.0, 0, log_y ? "gl" : "g", 0.0, 0);
  s.col0(kForeground);
  s.width(page.lw(1.5));
  const std::string xopt = x_numbers ? "bcnst" : "bcst";
  s.box(xopt.c_str(), 0.0, 0, log_y ? "bcnstvl" : "bcnstv", 0.0, 0);
  s.width(page.lw(1.0));
  if (x_numbers && !xlabel.empty()) s.mtex("b", 3.2, 0.5, 0.5, xlabel.c_str());
  if (!ylabel.empty()) s.mtex("l", 4.6, 0.5, 0.5, ylabel.c_str());
  if (!title.empty()) s.mtex("t", 1.0, 0.5, 0.5, title.c_str());
}

std::vector<std::size_t> stride_indices(std::size_t n, std::size_t max_points) {
  std::vector<std::size_t> idx;
  if (n == 0) return idx;
  max_points = std::max<std::size_t>(max_points, 2);
  const std::size_t stride = (n + max_points - 2) / (max_points - 1);
  for (std::size_t i = 0; i < n; i += std::max<std::size_t>(stride, 1)) idx.push_back(i);
  if (idx.back() != n - 1) idx.push_back(n - 1);
  return idx;
}

void minmax_decimate(const std::vector<double>& t, const std::vector<double>& y,
                     std::size_t buckets, std::vector<double>& t_out, std::vector<double>& y_out) {
  t_out.clear();
  y_out.clear();
  const std::size_t n = std::min(t.size(), y.size());
  if (n <= 2 * buckets) {
    t_out.assign(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(n));
    y_out.assign(y.begin(), y.begin() + static_cast<std::ptrdiff_t>(n));
    return;
  }
  const std::size_t per = (n + buckets - 1) / buckets;
  for (std::size_t b = 0; b < n; b += per) {
    const std::size_t e = std::min(n, b + per);
    std::size_t imin = b, imax = b;
    bool any_nan = false;
    for (std::size_t i = b; i < e; ++i) {
      if (!std::isfinite(y[i])) {
        any_nan = true;
        continue;
      }
      if (!std::isfinite(y[imin]) || y[i] < y[imin]) imin = i;
      if (!std::isfinite(y[imax]) || y[i] > y[imax]) imax = i;
    }
    const std::size_t first = std::min(imin, imax), second = std::max(imin, imax);
    t_out.push_back(t[first]);
    y_out.push_back(y[first]);
    if (second != first) {
      t_out.push_back(t[second]);
      y_out.push_back(y[second]);
    }
    if (any_nan) {  // keep the gap visible
      t_out.push_back(t[e - 1]);
      y_out.push_back(std::numeric_limits<double>::quiet_NaN());
    }
  }
}

std::string escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    out += c;
    if (c == '#') out += '#';
  }
  return out;
}

void renumber_svg_surfaces(const std::filesystem::path& file) {
  std::string text;
  {
    std::ifstream in(file, std::ios::binary);
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::map<std::string, std::string> ids;
  std::string out;
  out.reserve(text.size());
  const std::string key = "surface";
  std::size_t pos = 0;
  while (true) {
    const std::size_t at = text.find(key, pos);
    if (at == std::string::npos) break;
    std::size_t end = at + key.size();
    while (end < text.size() && std::isdigit(static_cast<unsigned char>(text[end]))) ++end;
    out.append(text, pos, end - pos);
    if (end > at + key.size()) {
      const std::string digits = text.substr(at + key.size(), end - at - key.size());
      auto [it, fresh] = ids.emplace(digits, std::to_string(ids.size() + 1));
      out.resize(out.size() - digits.size());
      out += it->second;
    }
    pos = end;
  }
  out.append(text, pos, std::string::npos);
  std::ofstream o(file, std::ios::binary | std::ios::trunc);
  o << out;
}

}  // namespace fleetform::plot::detail
