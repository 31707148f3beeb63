#pragma once
// A robot's occupancy grid learned from its lidar (docs/navigation.md): per cell the log-odds
// L = ln(p / (1 - p)) of being occupied, updated by the inverse sensor model of Thrun, Burgard and
// Fox (Probabilistic Robotics, §9.2): L += l_occ in the cell a beam ends in, L += l_free in every
// cell the beam crosses before it, clamped to [l_min, l_max] so that the map can change its mind.
// Beams are walked exactly, cell by cell (Amanatides and Woo's traversal). The grid is axis-aligned
// in the world frame; cell (col, row) covers origin + resolution * [col, col + 1) x [row, row + 1).
#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include "fleetform/common/config_error.hpp"
#include "fleetform/common/named_enum.hpp"
#include "fleetform/common/types.hpp"
#include "fleetform/world/occupancy_grid.hpp"

namespace fleetform::nav {

/// What a cell is believed to be: by its probability against the two thresholds of the config.
enum class CellState { unknown, free, occupied };

/// A grid cell (column, row), row 0 at the bottom (lowest y), as in world::OccupancyGrid.
struct Cell {
  int col = 0;
  int row = 0;
  friend bool operator==(const Cell&, const Cell&) = default;
};

struct LogOddsConfig {
  double resolution_m = 0.1;      // m per cell, > 0
  int width = 200;                // columns, >= 1
  int height = 200;               // rows, >= 1 (width * height <= 2^26)
  Vec2 origin = Vec2::Zero();     // m: world position of the lower-left corner of cell (0, 0)
  double l_occ = 0.85;            // added where a beam ends, > 0 (ln(0.7 / 0.3): p_hit = 0.7)
  double l_free = -0.4;           // added where a beam passes, < 0 (ln(0.4 / 0.6): p_pass = 0.4)
  double l_min = -2.0;            // clamp, < 0 (p = 0.12)
  double l_max = 3.5;             // clamp, > 0 (p = 0.97)
  double occupied_thresh = 0.65;  // p > this: occupied
  double free_thresh = 0.45;      // p < this: free (one free pass, p = 0.4, makes a cell free)
};

/// The config of a grid covering the rectangle [min, max] (e.g. a world's bounds) at
/// `resolution_m`: origin = min, width and height rounded up to whole cells; the other fields as
/// `defaults`. @pre max > min on both axes, resolution_m > 0 (all finite), at most 2^26 cells.
/// @throws std::invalid_argument otherwise.
LogOddsConfig covering(const Vec2& min, const Vec2& max, double resolution_m,
                       const LogOddsConfig& defaults = {});

/// Every problem, keys `resolution`, `width`, `height`, `origin`, `l_occ`, `l_free`, `l_min`,
/// `l_max`, `occupied_thresh`, `free_thresh`.
ConfigErrors validate(const LogOddsConfig& config);

class LogOddsGrid {
 public:
  /// Every cell starts at L = 0 (p = 0.5, unknown). Allocates the cells and the per-scan marks
  /// once; integrate_scan() never allocates.
  /// @throws std::invalid_argument listing validate(config)'s problems.
  explicit LogOddsGrid(const LogOddsConfig& config);

  /// Integrates one scan taken from `pose` = (x, y, theta) (the estimate the map is built with):
  /// beam k points at theta + angles[k] and read ranges[k]. A reading < max_range_m ends in an
  /// occupied cell; a reading >= max_range_m (nothing hit) marks the cells up to max_range_m free
  /// only; a reading that is not finite or <= 0 is ignored (ROS's invalid readings). Each cell
  /// changes at most once per scan, occupied winning over free (so the many beams crossing the
  /// cells next to the robot count once, and a beam's end is not erased by its neighbours'
  /// passes). Parts of beams outside the grid are dropped. O(sum of cells crossed), no allocation.
  /// @pre angles.size() == ranges.size(), max_range_m > 0 and finite, finite pose
  /// @throws std::invalid_argument otherwise.
  void integrate_scan(const Vec3& pose, std::span<const double> angles,
                      std::span<const double> ranges, double max_range_m);

  const LogOddsConfig& config() const { return config_; }
  int width() const { return config_.width; }
  int height() const { return config_.height; }
  bool contains(const Cell& c) const {
    return c.col >= 0 && c.row >= 0 && c.col < config_.width && c.row < config_.height;
  }
  /// The cell holding world point p (may lie outside the grid: check contains()).
  Cell cell_of(const Vec2& p) const;
  /// World position of a cell's centre.
  Vec2 center(const Cell& c) const;

  /// @pre contains(c) (unchecked, like std::vector::operator[]).
  double log_odds(const Cell& c) const { return log_odds_[index(c)]; }
  /// 1 - 1 / (1 + e^L). @pre contains(c).
  double probability(const Cell& c) const;
  /// occupied when p > occupied_thresh, free when p < free_thresh, else unknown. @pre contains(c).
  CellState state(const Cell& c) const;

  /// The grid with ROS OccupancyGrid values (100 occupied, 0 free, -1 unknown), origin yaw 0.
  world::OccupancyGrid to_occupancy_grid() const;
  /// The same into `out`, reusing its cells (no allocation once it has held this grid).
  void to_occupancy_grid(world::OccupancyGrid& out) const;

 private:
  std::size_t index(const Cell& c) const {
    return static_cast<std::size_t>(c.row) * config_.width + c.col;
  }
  void update(std::size_t i, bool hit);

  LogOddsConfig config_;
  double l_occupied_above_ = 0.0, l_free_below_ = 0.0;  // the thresholds as log-odds
  std::vector<float> log_odds_;
  // mark_[i] == 2 * scan + 1: cell i was made occupied in this scan, 2 * scan: made free.
  std::vector<std::uint64_t> mark_;
  std::uint64_t scan_ = 0;
};

}  // namespace fleetform::nav

template <>
struct fleetform::EnumNames<fleetform::nav::CellState> {
  static constexpr std::array<std::pair<fleetform::nav::CellState, std::string_view>, 3> values{
      {{fleetform::nav::CellState::unknown, "unknown"},
       {fleetform::nav::CellState::free, "free"},
       {fleetform::nav::CellState::occupied, "occupied"}}};
};
