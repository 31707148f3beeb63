// The replay's world layers: polygons and walls as point lists, an occupancy map as runs of
// occupied cells in the map frame (the page places them by the map's origin), and the lidar scans
// grouped per robot so that the page draws the beams of the robot the user selects.
#include "plot/replay_world.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "fleetform/world/occupancy_grid.hpp"
#include "plot/figure_kit.hpp"
#include "plot/map_runs.hpp"

namespace fleetform::plot::detail {

using nlohmann::json;

namespace {

constexpr std::size_t kMaxMapRuns = 200000;      // occupied runs kept; a larger map is not drawn
constexpr std::size_t kMaxScanValues = 400000;   // ranges kept over all robots (scans thinned)
constexpr std::size_t kMaxHistoryRuns = 200000;  // learned-map snapshot runs kept in all

double round_to(double v, double step) {
  return std::isfinite(v) ? std::round(v / step) * step : v;
}

/// The polygons and walls: {"p": [[x, y], ...], "w": wall thickness (0: a polygon)}.
json shapes_json(const RunData& run) {
  json out = json::array();
  auto points = [](const std::vector<Vec2>& list) {
    json p = json::array();
    for (const Vec2& v : list) p.push_back({round_to(v.x(), 1e-3), round_to(v.y(), 1e-3)});
    return p;
  };
  for (const auto& polygon : run.world.polygons) out.push_back({{"p", points(polygon)}, {"w", 0}});
  for (const auto& wall : run.world.walls) {
    out.push_back({{"p", points(wall.points)}, {"w", round_to(wall.thickness_m, 1e-3)}});
  }
  return out;
}

/// {"origin": [x, y, yaw], "res": m, "runs": [[row, first col, end col), ...]} of the occupied
/// cells (value 100), or null when the map cannot be read (the run itself read it; a map moved
/// away since is simply not drawn) or has too many runs.
json map_json(const std::string& path) {
  world::OccupancyGrid grid;
  try {
    grid = world::load_map(path);
  } catch (const std::exception&) {
    return nullptr;
  }
  const std::vector<OccupiedRun> occupied = occupied_runs(grid);
  if (occupied.size() > kMaxMapRuns) return nullptr;
  json runs = json::array();
  for (const OccupiedRun& r : occupied) runs.push_back({r.row, r.first_col, r.end_col});
  return {{"origin", {grid.origin.x(), grid.origin.y(), grid.origin.z()}},
          {"res", grid.resolution_m},
          {"runs", std::move(runs)}};
}

/// The runs of cells satisfying `keep` as [[row, first col, end col), ...]; null beyond
/// kMaxMapRuns.
template <class Keep>
json runs_json(const world::OccupancyGrid& grid, Keep keep) {
  const std::vector<OccupiedRun> found = cell_runs(grid, keep);
  if (found.size() > kMaxMapRuns) return nullptr;
  json runs = json::array();
  for (const OccupiedRun& r : found) runs.push_back({r.row, r.first_col, r.end_col});
  return runs;
}

/// The navigating leader's learned grid at the end: {"origin", "res", "unknown": runs,
/// "occupied": runs} (free cells are the rest), or null when it has too many runs.
json learned_json(const world::OccupancyGrid& grid) {
  json unknown = runs_json(grid, [](std::int8_t v) { return v < 0; });
  json occupied = runs_json(grid, [](std::int8_t v) { return v >= world::kCellOccupied; });
  if (unknown.is_null() || occupied.is_null()) return nullptr;
  return {{"origin", {grid.origin.x(), grid.origin.y(), grid.origin.z()}},
          {"res", grid.resolution_m},
          {"unknown", std::move(unknown)},
          {"occupied", std::move(occupied)}};
}

/// The learned grid's snapshots of learned_map_history.csv: {"t": [times], "unknown": [runs of a
/// snapshot, ...], "occupied": [...]}, in time order. Thinned to every k-th snapshot (the first
/// kept) with the least k that keeps at most kMaxHistoryRuns runs in all.
json history_json(const MapHistory& h) {
  std::vector<std::size_t> first;  // the first row of every snapshot, then h.size()
  for (std::size_t r = 0; r < h.size(); ++r) {
    if (r == 0 || h.t[r] != h.t[r - 1]) first.push_back(r);
  }
  const std::size_t snapshots = first.size();
  first.push_back(h.size());
  auto kept_runs = [&](std::size_t stride) {
    std::size_t n = 0;
    for (std::size_t k = 0; k < snapshots; k += stride) n += first[k + 1] - first[k];
    return n;
  };
  std::size_t stride = std::max<std::size_t>(1, (h.size() + kMaxHistoryRuns - 1) / kMaxHistoryRuns);
  while (stride < snapshots && kept_runs(stride) > kMaxHistoryRuns) ++stride;
  json t = json::array(), unknown = json::array(), occupied = json::array();
  for (std::size_t k = 0; k < snapshots; k += stride) {
    json u = json::array(), o = json::array();
    for (std::size_t r = first[k]; r < first[k + 1]; ++r) {
      (h.occupied[r] ? o : u).push_back({h.row[r], h.first_col[r], h.end_col[r]});
    }
    t.push_back(round_to(h.t[first[k]], 1e-3));
    unknown.push_back(std::move(u));
    occupied.push_back(std::move(o));
  }
  return {{"t", std::move(t)}, {"unknown", std::move(unknown)}, {"occupied", std::move(occupied)}};
}

/// {"<robot>": {"a": [beam angles], "t": [scan times], "r": [[ranges of a scan], ...]}, ...}.
/// Scans are the rows of one robot with one time; every scan of a robot has the same beams (the
/// lidar's), so the angles are stored once. Thinned evenly in time to kMaxScanValues ranges.
json scans_json(const ScanSeries& s) {
  struct Scans {
    std::vector<double> angles;
    std::vector<double> times;
    std::vector<std::vector<double>> ranges;
  };
  std::map<int, Scans> by_robot;
  for (std::size_t r = 0; r < s.size(); ++r) {
    Scans& scans = by_robot[s.robot[r]];
    if (scans.times.empty() || scans.times.back() != s.t[r] || s.beam[r] == 0) {
      scans.times.push_back(s.t[r]);
      scans.ranges.emplace_back();
    }
    std::vector<double>& ranges = scans.ranges.back();
    if (scans.ranges.size() == 1) scans.angles.push_back(s.angle[r]);
    ranges.push_back(s.range[r]);
  }
  std::size_t values = 0;
  for (const auto& [robot, scans] : by_robot) values += scans.times.size() * scans.angles.size();
  const std::size_t stride =
      std::max<std::size_t>(1, (values + kMaxScanValues - 1) / kMaxScanValues);
  json out = json::object();
  for (const auto& [robot, scans] : by_robot) {
    json a = json::array(), t = json::array(), r = json::array();
    for (double v : scans.angles) a.push_back(round_to(v, 1e-4));
    for (std::size_t k = 0; k < scans.times.size(); k += stride) {
      if (scans.ranges[k].size() != scans.angles.size()) continue;  // a cut-off last scan
      t.push_back(round_to(scans.times[k], 1e-3));
      json one = json::array();
      for (double v : scans.ranges[k]) one.push_back(round_to(v, 1e-3));
      r.push_back(std::move(one));
    }
    out[std::to_string(robot)] = {{"a", std::move(a)}, {"t", std::move(t)}, {"r", std::move(r)}};
  }
  return out;
}

}  // namespace

void add_world_layers(json& data, const RunData& run) {
  if (!run.world.polygons.empty() || !run.world.walls.empty()) data["shapes"] = shapes_json(run);
  if (!run.world.map.empty()) {
    if (json map = map_json(run.world.map); !map.is_null()) data["map"] = std::move(map);
  }
  if (run.learned_map) {
    if (json learned = learned_json(*run.learned_map); !learned.is_null())
      data["learned"] = std::move(learned);
    json path = json::array();
    for (const Vec2& p : run.planned_path)
      path.push_back({round_to(p.x(), 1e-3), round_to(p.y(), 1e-3)});
    if (data.contains("learned")) data["learned"]["path"] = std::move(path);
    if (data.contains("learned") && run.learned_map_history && run.learned_map_history->size() > 0)
      data["learned"]["history"] = history_json(*run.learned_map_history);
  }
  if (run.scans && run.scans->size() > 0) data["scans"] = scans_json(*run.scans);
}

}  // namespace fleetform::plot::detail
