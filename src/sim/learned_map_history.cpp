// Snapshots of the learned grid (learned_map_history.hpp): per row the runs of unknown and of
// occupied cells, with the same thresholds as the replay's final map (value < 0 unknown, value
// >= 100 occupied, the rest free).
#include "learned_map_history.hpp"

#include <cmath>
#include <string_view>

#include "fleetform/io/run_folder_schema.hpp"

namespace fleetform::sim {
namespace {

namespace schema = io::run_folder;

constexpr std::int8_t kFree = 0, kUnknown = 1, kOccupied = 2;
constexpr std::int8_t kNone = -1;  // no snapshot yet: differs from every state

std::int8_t state_of(std::int8_t value) {
  if (value < 0) return kUnknown;
  return value >= world::kCellOccupied ? kOccupied : kFree;
}

constexpr std::string_view kUnknownWord = schema::kMapCellStates[0];
constexpr std::string_view kOccupiedWord = schema::kMapCellStates[1];

}  // namespace

LearnedMapHistory::LearnedMapHistory(const std::filesystem::path& dir, const Simulation& sim) {
  const scenario::Scenario& sc = sim.scenario();
  const bool learns = sc.leader && sc.leader->navigation &&
                      sc.leader->navigation->map == scenario::NavigationMap::unknown;
  const world::OccupancyGrid* grid = sim.navigation_grid();
  every_s_ = sc.output.map_every_or_default_s();
  if (!learns || grid == nullptr || !(every_s_ > 0.0)) return;
  written_.assign(grid->cells.size(), kNone);
  csv_ = std::make_unique<io::CsvWriter>(dir / schema::kLearnedMapHistory.name,
                                         schema::kLearnedMapHistory.header());
}

void LearnedMapHistory::on_log(const Simulation& sim) {
  if (!csv_) return;
  const double t = sim.time_s();
  // The period t falls in; the small slack keeps t = k * every (up to rounding) in period k.
  const auto period = static_cast<long long>(std::floor(t / every_s_ + 1e-9));
  if (period <= period_) return;
  period_ = period;
  const world::OccupancyGrid& grid = *sim.navigation_grid();
  bool changed = false;
  for (std::size_t c = 0; c < grid.cells.size() && !changed; ++c) {
    changed = state_of(grid.cells[c]) != written_[c];
  }
  if (!changed) return;
  for (int row = 0; row < grid.height; ++row) {
    const std::size_t base = static_cast<std::size_t>(row) * grid.width;
    int col = 0;
    while (col < grid.width) {
      const std::int8_t s = state_of(grid.cells[base + col]);
      int end = col + 1;
      while (end < grid.width && state_of(grid.cells[base + end]) == s) ++end;
      for (int k = col; k < end; ++k) written_[base + k] = s;
      if (s != kFree) {
        csv_->field(t).field(row).field(col).field(end);
        csv_->field(s == kUnknown ? kUnknownWord : kOccupiedWord).end_row();
      }
      col = end;
    }
  }
}

void LearnedMapHistory::close() {
  if (csv_) csv_->close();
}

}  // namespace fleetform::sim
