// render_figures: every run figure of a run folder, as PNG and SVG in plots/.
#include <algorithm>
#include <cmath>

#include "fleetform/plot/plot.hpp"
#include "plot/run_figures.hpp"

namespace fleetform::plot {

namespace fs = std::filesystem;
using namespace detail;

std::vector<std::string> render_figures(const fs::path& run_dir, const PlotOptions& options) {
  return render_figures(load_run(run_dir), options);
}

std::vector<std::string> render_figures(const RunData& run, const PlotOptions& options) {
  const fs::path& run_dir = run.dir;
  const Style st = make_style(run, options);
  const fs::path out = run_dir / "plots";
  fs::create_directories(out);
  const int w = std::max(options.width_px, 200);

  struct Fig {
    const char* name;
    double aspect;  // height / width
    bool enabled;
    void (*draw)(Page&, const Style&);
  };
  bool has_nn = run.nn && !run.nn->t.empty();
  bool has_slam = run.slam && !run.slam->t.empty();
  bool has_formation = run.formation && !run.formation->t.empty();
  bool has_robots = run.robots.ticks() > 0;
  // The map's page follows the world's shape (plus the legend column or rows).
  const double map_aspect = map_layout(compute_map_window(run)).page_aspect;
  // The names and order of io::run_folder::kFigures (tests/plot checks that a full run gives them).
  const std::vector<Fig> figs = {
      {"map", map_aspect, true, figure_map},
      {"formation_errors", 0.6, has_formation, figure_formation_errors},
      {"tracking_error", 0.6, has_robots, figure_tracking_error},
      {"torques", 0.8, has_robots && !st.selection.empty(), figure_torques},
      {"nn_weights", 0.8, has_nn, figure_nn_weights},
      {"slam_error", 1.0, has_slam, figure_slam_error},
      {"slam_nees", 0.6, has_slam, figure_slam_nees},
  };
  std::vector<std::string> written;
  for (const Fig& f : figs) {
    if (!f.enabled) continue;
    const int h = static_cast<int>(std::lround(w * f.aspect));
    if (options.png) {
      Page page(out / (std::string(f.name) + ".png"), "pngcairo", w, h, options.font_scale);
      f.draw(page, st);
    }
    if (options.svg) {
      const fs::path file = out / (std::string(f.name) + ".svg");
      {
        Page page(file, "svgcairo", w, h, options.font_scale);
        f.draw(page, st);
      }
      renumber_svg_surfaces(file);
    }
    written.emplace_back(f.name);
  }
  return written;
}

}  // namespace fleetform::plot
