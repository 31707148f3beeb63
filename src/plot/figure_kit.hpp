#pragma once
// Shared helpers of the PLplot figures: one page per output file, a fixed colour map 0, legends,
// NaN-aware lines and decimation. Private to fleetform_plot.
#include <plstream.h>

#include <filesystem>
#include <string>
#include <vector>

namespace fleetform::plot::detail {

// Colour map 0 layout (set identically on every page so PNG and SVG agree).
enum Color : int {
  kBackground = 0,
  kForeground = 1,
  kGrid = 2,
  kObstacleFill = 3,
  kObstacleEdge = 4,
  kLandmark = 5,
  kSlam = 6,
  kBand = 7,
  kBand2 = 8,
  kPolygon = 9,
  kPolygonLight = 10,
  kMarker = 11,
  kPalette0 = 12,  // kPaletteSize distinct series colours follow
};
inline constexpr int kPaletteSize = 20;
inline int palette(int i) {
  return kPalette0 + ((i % kPaletteSize) + kPaletteSize) % kPaletteSize;
}
/// Translucent copies of the series colours follow them (for filled end-pose bodies, so that a
/// start marker underneath stays visible).
inline constexpr int kAlpha0 = kPalette0 + kPaletteSize;
/// Fault lines and markers, and the shading of sensor outages (after the translucent copies, so
/// the indices above keep their colours).
inline constexpr int kFault = kAlpha0 + kPaletteSize;
inline constexpr int kOutage = kFault + 1;
/// The learned map of a navigating leader (map.yaml of the run folder): unknown and occupied cells
/// in two greys under the paths (free cells stay white).
inline constexpr int kMapUnknown = kOutage + 1;
inline constexpr int kMapOccupied = kMapUnknown + 1;
inline constexpr int kColorCount = kMapOccupied + 1;
inline constexpr int kFaultRgb[3] = {148, 0, 211};     // dark violet: no series colour is near
inline constexpr int kOutageRgb[3] = {255, 236, 179};  // light amber
inline constexpr int kMapUnknownRgb[3] = {226, 226, 226};
inline constexpr int kMapOccupiedRgb[3] = {96, 96, 96};
inline int translucent(int palette_index) {
  return palette_index - kPalette0 + kAlpha0;
}

/// The sRGB values of a colour index, for the HTML replay to use the same colours.
void color_rgb(int index, int& r, int& g, int& b);

/// Checks once that PLplot knows the cairo devices; throws std::runtime_error if not (PLplot would
/// otherwise exit() the process).
void require_device(const char* device);

/// One output file. The constructor starts the stream; the destructor finishes the file.
class Page {
 public:
  Page(const std::filesystem::path& file, const char* device, int width_px, int height_px,
       double font_scale);
  ~Page();
  Page(const Page&) = delete;
  Page& operator=(const Page&) = delete;

  plstream& s() { return *pls_; }
  /// Line width in device units scaled with the page width (1.0 = a thin hairline-plus line).
  double lw(double w) const { return w * width_px_ / 1200.0; }
  double font_scale() const { return font_scale_; }

 private:
  plstream* pls_;
  int width_px_;
  double font_scale_;
};

struct LegendEntry {
  enum Kind { kLine, kSymbol, kBox } kind = kLine;
  int color = kForeground;
  int style = 1;  // PLplot line style 1..8
  double width = 1.0;
  std::string text;
  std::string symbol = "●";
  double symbol_scale = 1.0;
};

/// Draws a legend with a white background and a frame at `position` (PL_POSITION_* flags).
void draw_legend(Page& page, const std::vector<LegendEntry>& entries, int position, double x,
                 double y, double text_scale = 0.8, int ncolumn = 1);

/// Draws a polyline, splitting it at NaN values.
void draw_line(plstream& s, const std::vector<double>& x, const std::vector<double>& y);

/// Viewport with axes box, labels and optional grid; `log_y` expects log10 world y values.
void draw_axes(Page& page, double vx0, double vx1, double vy0, double vy1, double x0, double x1,
               double y0, double y1, const std::string& xlabel, const std::string& ylabel,
               const std::string& title, bool log_y = false, bool x_numbers = true);

/// Indices 0, k, 2k, ..., last with at most `max_points` entries (stride decimation).
std::vector<std::size_t> stride_indices(std::size_t n, std::size_t max_points);

/// Min/max bucket decimation of a time series (keeps peaks): returns at most ~2 * buckets points.
void minmax_decimate(const std::vector<double>& t, const std::vector<double>& y,
                     std::size_t buckets, std::vector<double>& t_out, std::vector<double>& y_out);

/// PLplot treats '#' as an escape character; doubles it in user text.
std::string escape(const std::string& text);

/// cairo names SVG groups "surface<N>" with a process-wide counter; renumbering them in order of
/// appearance makes the file depend on its content only (same figure -> same bytes).
void renumber_svg_surfaces(const std::filesystem::path& file);

}  // namespace fleetform::plot::detail
