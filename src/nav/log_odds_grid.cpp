#include "fleetform/nav/log_odds_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "nav/config_check.hpp"
#include "nav/grid_traversal.hpp"

namespace fleetform::nav {

namespace {

double logit(double p) {
  return std::log(p / (1.0 - p));
}

}  // namespace

LogOddsConfig covering(const Vec2& min, const Vec2& max, double resolution_m,
                       const LogOddsConfig& defaults) {
  if (!min.allFinite() || !max.allFinite() || !(max.x() > min.x()) || !(max.y() > min.y()))
    throw std::invalid_argument("covering: max must be > min on both axes (finite)");
  if (!std::isfinite(resolution_m) || !(resolution_m > 0.0))
    throw std::invalid_argument("covering: resolution_m must be > 0 and finite");
  const Vec2 cells = ((max - min) / resolution_m).array().ceil();
  if (!(cells.x() * cells.y() <= static_cast<double>(1LL << 26)))
    throw std::invalid_argument("covering: more than 2^26 cells at this resolution");
  LogOddsConfig c = defaults;
  c.resolution_m = resolution_m;
  c.origin = min;
  c.width = static_cast<int>(cells.x());
  c.height = static_cast<int>(cells.y());
  return c;
}

ConfigErrors validate(const LogOddsConfig& c) {
  ConfigErrors e;
  require(e, std::isfinite(c.resolution_m) && c.resolution_m > 0.0, "resolution",
          "must be > 0 (m per cell)");
  require(e, c.width >= 1, "width", "must be >= 1 (cells)");
  require(e, c.height >= 1, "height", "must be >= 1 (cells)");
  require(e,
          c.width < 1 || c.height < 1 || static_cast<long long>(c.width) * c.height <= (1LL << 26),
          "width", "width * height must be <= 2^26 cells");
  require(e, c.origin.allFinite(), "origin", "must be finite");
  require(e, std::isfinite(c.l_occ) && c.l_occ > 0.0, "l_occ", "must be > 0");
  require(e, std::isfinite(c.l_free) && c.l_free < 0.0, "l_free", "must be < 0");
  require(e, std::isfinite(c.l_min) && c.l_min < 0.0, "l_min", "must be < 0");
  require(e, std::isfinite(c.l_max) && c.l_max > 0.0, "l_max", "must be > 0");
  require(e, c.occupied_thresh > 0.0 && c.occupied_thresh < 1.0, "occupied_thresh",
          "must be in (0, 1)");
  require(e, c.free_thresh > 0.0 && c.free_thresh < 1.0, "free_thresh", "must be in (0, 1)");
  require(e, !(c.free_thresh > c.occupied_thresh), "free_thresh", "must be <= occupied_thresh");
  return e;
}

LogOddsGrid::LogOddsGrid(const LogOddsConfig& config) : config_(config) {
  detail::throw_if_invalid(validate(config), "LogOddsGrid");
  l_occupied_above_ = logit(config.occupied_thresh);
  l_free_below_ = logit(config.free_thresh);
  const std::size_t n = static_cast<std::size_t>(config.width) * config.height;
  log_odds_.assign(n, 0.0f);
  mark_.assign(n, 0);
}

Cell LogOddsGrid::cell_of(const Vec2& p) const {
  const Vec2 q = (p - config_.origin) / config_.resolution_m;
  return {static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y()))};
}

Vec2 LogOddsGrid::center(const Cell& c) const {
  return config_.origin + config_.resolution_m * Vec2(c.col + 0.5, c.row + 0.5);
}

double LogOddsGrid::probability(const Cell& c) const {
  return 1.0 - 1.0 / (1.0 + std::exp(static_cast<double>(log_odds(c))));
}

CellState LogOddsGrid::state(const Cell& c) const {
  const double l = log_odds(c);
  if (l > l_occupied_above_) return CellState::occupied;
  if (l < l_free_below_) return CellState::free;
  return CellState::unknown;
}

void LogOddsGrid::update(std::size_t i, bool hit) {
  if (mark_[i] >= 2 * scan_) return;  // already changed by this scan
  mark_[i] = 2 * scan_ + (hit ? 1 : 0);
  const double l = log_odds_[i] + (hit ? config_.l_occ : config_.l_free);
  log_odds_[i] = static_cast<float>(std::clamp(l, config_.l_min, config_.l_max));
}

void LogOddsGrid::integrate_scan(const Vec3& pose, std::span<const double> angles,
                                 std::span<const double> ranges, double max_range_m) {
  if (angles.size() != ranges.size())
    throw std::invalid_argument("integrate_scan: angles and ranges differ in size");
  if (!std::isfinite(max_range_m) || !(max_range_m > 0.0))
    throw std::invalid_argument("integrate_scan: max_range_m must be > 0 and finite");
  if (!pose.allFinite()) throw std::invalid_argument("integrate_scan: the pose must be finite");
  ++scan_;
  const double inv_res = 1.0 / config_.resolution_m;
  const Vec2 o = (pose.head<2>() - config_.origin) * inv_res;  // in cells
  // Pass 1: the end cells, so that pass 2's free passes cannot undo a hit of this scan.
  for (std::size_t k = 0; k < ranges.size(); ++k) {
    const double r = ranges[k];
    if (!std::isfinite(r) || !(r > 0.0) || r >= max_range_m) continue;
    const double a = pose.z() + angles[k];
    const Vec2 end = o + (r * inv_res) * Vec2(std::cos(a), std::sin(a));
    const Cell c{static_cast<int>(std::floor(end.x())), static_cast<int>(std::floor(end.y()))};
    if (contains(c)) update(index(c), true);
  }
  // Pass 2: every cell before the end (to max range for beams without a hit) becomes freer.
  for (std::size_t k = 0; k < ranges.size(); ++k) {
    const double r = std::min(ranges[k], max_range_m);
    if (!std::isfinite(r) || !(r > 0.0)) continue;
    const double a = pose.z() + angles[k];
    const Vec2 end = o + (r * inv_res) * Vec2(std::cos(a), std::sin(a));
    detail::traverse_cells(o, end, config_.width, config_.height, [&](int col, int row) {
      update(static_cast<std::size_t>(row) * config_.width + col, false);
    });
  }
}

world::OccupancyGrid LogOddsGrid::to_occupancy_grid() const {
  world::OccupancyGrid out;
  to_occupancy_grid(out);
  return out;
}

void LogOddsGrid::to_occupancy_grid(world::OccupancyGrid& out) const {
  out.width = config_.width;
  out.height = config_.height;
  out.resolution_m = config_.resolution_m;
  out.origin = Vec3(config_.origin.x(), config_.origin.y(), 0.0);
  out.cells.resize(log_odds_.size());
  for (std::size_t i = 0; i < log_odds_.size(); ++i) {
    const double l = log_odds_[i];
    out.cells[i] = l > l_occupied_above_
                       ? world::kCellOccupied
                       : (l < l_free_below_ ? world::kCellFree : world::kCellUnknown);
  }
}

}  // namespace fleetform::nav
