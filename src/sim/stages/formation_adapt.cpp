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
//
// mode column (docs/navigation.md "The formation through gaps"): a scan with room < min_radius
// (not even the smallest polygon fits) puts the followers in line: follower k (k = 1..n, the
// foremost along the leader's heading first, fixed until the polygon re-forms) is attracted to
// the point of the leader's driven path at arc length k * column_spacing behind the leader's
// control point. The polygon re-forms at min_radius (and regrows as above) once the leader has
// driven max(0, n * column_spacing - behind) + column_hold since the last scan that needed the
// column: by then the last follower's point has left the narrow part too (column_exit_m).
#include <algorithm>
#include <cmath>

#include "fleetform/nav/free_width.hpp"
#include "sim/metrics_recorder.hpp"
#include "sim/stages/stages.hpp"

namespace fleetform::sim {
namespace {

constexpr double kTrailStep_m = 0.05;  // the leader's path is stored every 5 cm

const formation::AdaptConfig& config(const Model& m) {
  return m.scenario.formation.adapt;
}

bool active(const Model& m, const Data& d) {
  if (config(m).mode == formation::AdaptMode::off || d.groups.empty()) return false;
  const int leader = d.groups[0].leader;
  return leader >= 0 && m.robots[static_cast<std::size_t>(leader)].lidar.has_value() &&
         d.robots[static_cast<std::size_t>(leader)].in_world;
}

/// w - r_follower - margin from the leader's latest scan: the radius the polygon may have.
double room_beside_leader(const Model& m, Data& d, std::size_t leader) {
  const formation::AdaptConfig& cfg = config(m);
  // A navigating leader's stage has masked this tick's scan already (it runs first): the same
  // robots at the same states give the same beams, so that scan serves here too.
  std::span<const double> masked(d.adapt.masked_ranges);
  if (d.nav.leader == static_cast<int>(leader) && d.nav.masked_tick == d.tick) {
    masked = d.nav.masked_ranges;
  } else {
    mask_teammates(m, d, leader, d.adapt.masked_ranges);
  }
  const std::size_t begin = m.scan_offset[leader];
  const std::span<const double> angles(m.scan_angles.data() + begin, masked.size());
  const nav::FreeWidth w =
      nav::free_width(angles, masked, m.robots[leader].lidar->range_m, cfg.ahead, cfg.behind);
  return std::min(w.left_m, w.right_m) - d.adapt.follower_body_m - cfg.margin;
}

double smallest_radius(const Model& m, const GroupData& g) {
  return std::min(config(m).min_radius, g.nominal_radius_m);
}

void set_polygon(Data& d, GroupData& g, double radius_m, double spacing_m) {
  g.target_radius_m = radius_m;
  g.spacing_m = spacing_m;
  d.recorder->set_polygon(0, radius_m, spacing_m);
}

/// The order of the line: by position along the leader's heading, the foremost first (ties by
/// robot index), so that the followers keep their order along the way and no two swap places.
void rank_column(Data& d, const GroupData& g, std::size_t leader) {
  const model::RobotState& s = d.robots[leader].state;
  const Vec2 heading(std::cos(s.theta), std::sin(s.theta));
  const Vec2 p = d.control_points[leader];
  d.adapt.ranks.clear();
  for (const int f : g.followers) {
    const double ahead = (d.control_points[static_cast<std::size_t>(f)] - p).dot(heading);
    d.adapt.ranks.emplace_back(-ahead, f);
  }
  std::sort(d.adapt.ranks.begin(), d.adapt.ranks.end());
  d.adapt.column_order.clear();
  for (const auto& rank : d.adapt.ranks) d.adapt.column_order.push_back(rank.second);
}

/// How far the leader drives after the last narrow scan before the polygon re-forms. At that
/// scan the narrow part was at most `behind` behind the leader (the scan strip); the last of n
/// followers is n * column_spacing behind it along the path, so it has left the narrow part
/// after n * column_spacing - behind, plus column_hold to spare.
double column_exit_m(const formation::AdaptConfig& cfg, std::size_t n) {
  return std::max(0.0, static_cast<double>(n) * cfg.column_spacing - cfg.behind) + cfg.column_hold;
}

/// Column bookkeeping of one tick; true while the followers are in line.
bool update_column(const Model& m, Data& d, GroupData& g, std::size_t leader, bool narrow) {
  const formation::AdaptConfig& cfg = config(m);
  AdaptRuntime& a = d.adapt;
  const Vec2 p = d.control_points[leader];
  a.since_narrow_m += (p - a.last_leader_point).norm();
  a.last_leader_point = p;
  a.trail.add(p);
  const double floor = smallest_radius(m, g);
  if (narrow) {
    a.since_narrow_m = 0.0;
    if (!a.in_column) {
      a.in_column = true;
      rank_column(d, g, leader);
      set_polygon(d, g, floor, cfg.column_spacing);
    }
  } else if (a.in_column && a.since_narrow_m >= column_exit_m(cfg, g.followers.size())) {
    a.in_column = false;  // back to the smallest polygon; it regrows from there
    set_polygon(d, g, floor, m.scenario.formation.spacing * floor / g.nominal_radius_m);
    return false;
  }
  if (!a.in_column) return false;
  if (a.column_order.size() != g.followers.size()) rank_column(d, g, leader);  // a fault
  const std::span<Vec2> targets(a.column_targets.data(), a.column_order.size());
  a.trail.points_behind(p, cfg.column_spacing, targets);
  for (std::size_t k = 0; k < targets.size(); ++k) {
    a.path_points[static_cast<std::size_t>(a.column_order[k])] = targets[k];
  }
  const double dt = m.scenario.dt.control;
  a.column_time_s += dt;
  a.adapted_time_s += dt;
  a.min_radius_m = std::min(a.min_radius_m, floor);
  return true;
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
  if (config(m).mode != formation::AdaptMode::column) return;
  // Sized for every robot of the world in line (joins may add followers), never again.
  const std::size_t n = m.robots.size();
  d.adapt.trail =
      formation::PathTrail(static_cast<double>(n + 1) * config(m).column_spacing, kTrailStep_m);
  d.adapt.column_order.reserve(n);
  d.adapt.ranks.reserve(n);
  d.adapt.column_targets.resize(n);
  d.adapt.path_points.assign(n, Vec2::Zero());
  d.adapt.last_leader_point = control_point(m, d, i);
}

namespace stages {

bool formation_adapt(const Model& m, Data& d, const StageContext&) {
  if (!active(m, d)) return true;
  GroupData& g = d.groups[0];
  const auto leader = static_cast<std::size_t>(g.leader);
  const double floor = smallest_radius(m, g);
  bool narrow = false;
  if (d.tick % m.robots[leader].lidar_ticks == 0) {
    const double room = room_beside_leader(m, d, leader);
    d.adapt.wanted_radius_m = std::clamp(room, floor, g.nominal_radius_m);
    narrow = room < floor;
  }
  if (config(m).mode == formation::AdaptMode::column && update_column(m, d, g, leader, narrow))
    return true;
  // A fault may have changed the nominal polygon since the last scan.
  const double wanted = std::min(d.adapt.wanted_radius_m, g.nominal_radius_m);
  const double dt = m.scenario.dt.control;
  const double rho = g.target_radius_m;
  const double next = wanted < rho ? wanted : std::min(wanted, rho + config(m).regrow_rate * dt);
  if (next != rho)
    set_polygon(d, g, next, m.scenario.formation.spacing * next / g.nominal_radius_m);
  if (next < g.nominal_radius_m) d.adapt.adapted_time_s += dt;
  d.adapt.min_radius_m = std::min(d.adapt.min_radius_m, next);
  return true;
}

}  // namespace stages
}  // namespace fleetform::sim
