// The formation adapt stage (scenario key `formation.adapt`, docs/scenario.md "formation"): the
// polygon in force of the first formation follows the free width the leader's lidar measures
// across its heading, so that the followers pass a gap narrower than the nominal polygon.
//
// On each scan of the leader: w = min(left, right) of nav::free_width over the scan without the
// teammates, the room for the polygon beside the leader; the wanted radius is
//   rho* = clamp(w - r_follower - margin, min_radius, rho_nominal).
// Every tick the radius in force moves to rho*: at once when rho* is smaller (the walls are
// near), at most regrow_rate * dt larger otherwise (the gap is behind). The spacing in force is
// L * rho / rho_nominal (the polygon keeps its shape, paper eq. 13 at every size), and the
// formation metrics measure the 5 % rule against this polygon.
#include <algorithm>

#include "fleetform/nav/free_width.hpp"
#include "sim/metrics_recorder.hpp"
#include "sim/stages/stages.hpp"

namespace fleetform::sim {
namespace {

const formation::AdaptConfig& config(const Model& m) {
  return m.scenario.formation.adapt;
}

bool active(const Model& m, const Data& d) {
  if (config(m).mode == formation::AdaptMode::off || d.groups.empty()) return false;
  const int leader = d.groups[0].leader;
  return leader >= 0 && m.robots[static_cast<std::size_t>(leader)].lidar.has_value() &&
         d.robots[static_cast<std::size_t>(leader)].in_world;
}

/// rho* from the leader's latest scan.
double wanted_radius(const Model& m, Data& d, std::size_t leader, const GroupData& g) {
  const formation::AdaptConfig& cfg = config(m);
  std::span<double> masked(d.adapt.masked_ranges);
  mask_teammates(m, d, leader, masked);
  const std::size_t begin = m.scan_offset[leader];
  const std::span<const double> angles(m.scan_angles.data() + begin, masked.size());
  const nav::FreeWidth w =
      nav::free_width(angles, masked, m.robots[leader].lidar->range_m, cfg.ahead, cfg.behind);
  const double room = std::min(w.left_m, w.right_m) - d.adapt.follower_body_m - cfg.margin;
  const double floor = std::min(cfg.min_radius, g.nominal_radius_m);
  return std::clamp(room, floor, g.nominal_radius_m);
}

}  // namespace

void setup_formation_adapt(const Model& m, Data& d) {
  if (config(m).mode == formation::AdaptMode::off || d.groups.empty()) return;
  const int leader = d.groups[0].leader;
  if (leader < 0 || !m.robots[static_cast<std::size_t>(leader)].lidar) return;
  const auto i = static_cast<std::size_t>(leader);
  d.adapt.masked_ranges.resize(m.scan_offset[i + 1] - m.scan_offset[i]);
  for (const int f : d.groups[0].followers) {
    d.adapt.follower_body_m =
        std::max(d.adapt.follower_body_m, m.robots[static_cast<std::size_t>(f)].params.body_radius);
  }
  d.adapt.wanted_radius_m = d.groups[0].nominal_radius_m;
  d.adapt.min_radius_m = d.groups[0].nominal_radius_m;
}

namespace stages {

bool formation_adapt(const Model& m, Data& d, const StageContext&) {
  if (!active(m, d)) return true;
  GroupData& g = d.groups[0];
  const auto leader = static_cast<std::size_t>(g.leader);
  if (d.tick % m.robots[leader].lidar_ticks == 0)
    d.adapt.wanted_radius_m = wanted_radius(m, d, leader, g);
  // A fault may have changed the nominal polygon since the last scan.
  const double wanted = std::min(d.adapt.wanted_radius_m, g.nominal_radius_m);
  const double dt = m.scenario.dt.control;
  const double rho = g.target_radius_m;
  const double next = wanted < rho ? wanted : std::min(wanted, rho + config(m).regrow_rate * dt);
  if (next != rho) {
    g.target_radius_m = next;
    g.spacing_m = m.scenario.formation.spacing * next / g.nominal_radius_m;
    d.recorder->set_polygon(0, g.target_radius_m, g.spacing_m);
  }
  if (next < g.nominal_radius_m) d.adapt.adapted_time_s += dt;
  d.adapt.min_radius_m = std::min(d.adapt.min_radius_m, next);
  return true;
}

}  // namespace stages
}  // namespace fleetform::sim
