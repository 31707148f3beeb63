// The navigation stage (docs/navigation.md "In a scenario"): the navigating leader maps what its
// lidar sees at its estimated pose, keeps an A* path to its current goal (re-planned when newly
// seen cells block it, when the goal changes, or every replan_period), and the dynamic window
// chooses (v, omega) towards a carrot point on that path. The command becomes the leader's
// reference: the point P of its estimate moving at P' = v (cos th, sin th) + d omega (-sin th,
// cos th), so the kinematic law (p_d = p) asks exactly for (v, omega) and the dynamic controller
// tracks it. Runs on one thread: one leader.
#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

#include "fleetform/nav/map_iou.hpp"
#include "fleetform/nav/ros_map_writer.hpp"
#include "sim/stages/stages.hpp"

namespace fleetform::sim {
namespace {

constexpr double kCarrot_m = 1.0;  // how far ahead on the path the local planner aims
// The path keeps this much more than the local planner's safety radius from mapped walls: with
// the path as close as the safety radius, every arc along it would brake into that radius.
constexpr double kPathMargin_m = 0.25;
constexpr double kUndecidedPeriod_s = 0.1;  // decisions without a lidar (a known map)
// The preferred (wide) path is kept unless it is longer than the fallback's by both this factor
// and this length: 20 % of the way, and 3 m, about what going round the end of a wall at the
// formation's clearance (0.89 m in maze) instead of the body's costs (pi * 0.8 m), so that a
// short way left to a goal beyond a wall's end is not cut along the wall.
constexpr double kWideDetourFactor = 1.2;
constexpr double kWideDetour_m = 3.0;

const scenario::NavigationConfig& config(const Model& m) {
  return *m.scenario.leader->navigation;
}

/// Control ticks between two decisions: the lidar's period, else kUndecidedPeriod_s.
long long decision_ticks(const Model& m, std::size_t i) {
  if (m.robots[i].lidar) return m.robots[i].lidar_ticks;
  return std::max(1LL, std::llround(kUndecidedPeriod_s / m.scenario.dt.control));
}

/// The rectangle the grid covers: the world's bounds, else the start and the goals with a
/// margin of the lidar's range (at least 5 m) around them.
std::pair<Vec2, Vec2> extent(const Model& m, std::size_t i) {
  const scenario::Scenario& sc = m.scenario;
  if (sc.world.bounds) return {sc.world.bounds->min, sc.world.bounds->max};
  Vec2 lo(m.robots[i].start.x, m.robots[i].start.y), hi = lo;
  for (const Vec2& g : config(m).goals) {
    lo = lo.cwiseMin(g);
    hi = hi.cwiseMax(g);
  }
  const double margin = std::max(5.0, m.robots[i].lidar ? m.robots[i].lidar->range_m : 0.0);
  return {lo - Vec2(margin, margin), hi + Vec2(margin, margin)};
}

/// Index of the path point nearest to p (the path is short next to the grid: a linear scan).
std::size_t nearest_point(const nav::Path& path, const Vec2& p) {
  std::size_t best = 0;
  double best_d = 1e300;
  for (std::size_t k = 0; k < path.points.size(); ++k) {
    const double dist = (path.points[k] - p).squaredNorm();
    if (dist < best_d) {
      best_d = dist;
      best = k;
    }
  }
  return best;
}

bool inside(const world::OccupancyGrid& g, const Vec2& p) {
  const double x = (p.x() - g.origin.x()) / g.resolution_m,
               y = (p.y() - g.origin.y()) / g.resolution_m;
  return x >= 0.0 && y >= 0.0 && x < g.width && y < g.height;
}

/// Whether the straight segment a-b crosses no occupied cell of g (checked every half cell).
bool line_is_free(const world::OccupancyGrid& g, const Vec2& a, const Vec2& b) {
  const int steps = 1 + static_cast<int>(std::ceil(2.0 * (b - a).norm() / g.resolution_m));
  for (int k = 0; k <= steps; ++k) {
    const Vec2 q =
        (a + (b - a) * (static_cast<double>(k) / steps) - g.origin.head<2>()) / g.resolution_m;
    const int x = static_cast<int>(std::floor(q.x())), y = static_cast<int>(std::floor(q.y()));
    if (x >= 0 && y >= 0 && x < g.width && y < g.height && g.at(x, y) >= nav::kRosMapOccupiedFrom)
      return false;
  }
  return true;
}

/// After plan() said start_blocked: the centre of the nearest cell left free by that inflation
/// (nav.workspace.blocked), within the clearance + two cells of `from` and in its line of sight;
/// ties go to the lower cell index, so the choice is the same on every run. Empty when none.
std::optional<Vec2> escape_point(const NavigationRuntime& nav, const Vec2& from,
                                 double clearance_m) {
  const world::OccupancyGrid& g = nav.grid;
  const Vec2 q = (from - g.origin.head<2>()) / g.resolution_m;
  const int cx = static_cast<int>(std::floor(q.x())), cy = static_cast<int>(std::floor(q.y()));
  const int reach = 2 + static_cast<int>(std::ceil(clearance_m / g.resolution_m));
  int best_d2 = reach * reach + 1;
  std::optional<Vec2> best;
  for (int dy = -reach; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      const int x = cx + dx, y = cy + dy, d2 = dx * dx + dy * dy;
      if (x < 0 || y < 0 || x >= g.width || y >= g.height || d2 >= best_d2) continue;
      if (nav.workspace.blocked[static_cast<std::size_t>(y) * g.width + x] != 0) continue;
      const Vec2 centre = g.origin.head<2>() + g.resolution_m * Vec2(x + 0.5, y + 0.5);
      if (!line_is_free(g, from, centre)) continue;
      best_d2 = d2;
      best = centre;
    }
  }
  return best;
}

/// Plans from `from` with `clearance_m` into `out`; a start within that clearance of a mapped
/// wall plans from the nearest cell outside it (escape_point) instead.
void plan_escaping(NavigationRuntime& nav, const Vec2& from, const Vec2& goal, double clearance_m,
                   nav::Path& out) {
  nav::plan(nav.grid, from, goal, clearance_m, nav.workspace, out);
  if (out.status != nav::PlanStatus::start_blocked) return;
  if (const auto escape = escape_point(nav, from, clearance_m)) {
    nav::plan(nav.grid, *escape, goal, clearance_m, nav.workspace, out);
  }
}

/// Plans to the current goal; false (the run is stuck, d.divergence says why) without a path.
/// When the leader stands within the preferred clearance of a mapped wall (the local planner cuts
/// corners towards its carrot), the plan starts at the nearest cell outside that clearance: the
/// path leads back to the preferred clearance instead of running along the wall at the body's,
/// closer than the dynamic window's safety radius, where every forward arc is refused. A narrow
/// path (the drivable clearance, else the fallback's) replaces the preferred one when there is
/// none or when it is a long detour (kWideDetourFactor, kWideDetour_m).
bool replan(const Model& m, Data& d, const Vec2& from, double t_s) {
  NavigationRuntime& nav = d.nav;
  const Vec2& goal = config(m).goals[nav.goal];
  if (inside(nav.grid, from)) {
    plan_escaping(nav, from, goal, nav.preferred_clearance_m, nav.path);
    nav.used_clearance_m = nav.preferred_clearance_m;
    // The narrow way: first at the drivable clearance (beyond the local planner's safety radius,
    // so that it does not refuse every arc along the path), then at the fallback's.
    double narrow_m = nav.drivable_clearance_m;
    if (narrow_m < nav.preferred_clearance_m) {
      plan_escaping(nav, from, goal, narrow_m, nav.narrow_path);
    } else {
      nav.narrow_path.status = nav::PlanStatus::no_path;
    }
    if (nav.narrow_path.status != nav::PlanStatus::found) {
      narrow_m = nav.fallback_clearance_m;
      nav::plan(nav.grid, from, goal, narrow_m, nav.workspace, nav.narrow_path);
    }
    // A wide way is worth a detour, not any detour: through unknown cells (free to the planner)
    // the preferred clearance finds a way round a dense forest as long as some of it is unseen,
    // and the leader goes exploring for it instead of crossing.
    const bool wide = nav.path.status == nav::PlanStatus::found;
    if (nav.narrow_path.status == nav::PlanStatus::found &&
        (!wide || (nav.path.cost_m > kWideDetourFactor * nav.narrow_path.cost_m &&
                   nav.path.cost_m > nav.narrow_path.cost_m + kWideDetour_m))) {
      std::swap(nav.path, nav.narrow_path);
      nav.used_clearance_m = narrow_m;
    } else if (!wide) {
      std::swap(nav.path, nav.narrow_path);  // the fallback's status: the run is stuck
    }
  } else {
    nav.path.status = nav::PlanStatus::start_blocked;
  }
  nav.last_plan_s = t_s;
  nav.planned_goal = nav.goal;
  if (nav.path.status == nav::PlanStatus::found) return true;
  nav.stuck = true;
  nav.stuck_reason = nav.path.status;
  d.divergence = {nav.leader, t_s, "is stuck: no path to its goal on the map it knows"};
  return false;
}

/// The map, the path and the local planner's command, at a decision tick.
bool decide(const Model& m, Data& d, std::size_t i, double t_s) {
  NavigationRuntime& nav = d.nav;
  const RobotData& r = d.robots[i];
  const Vec3 pose(r.estimate.x, r.estimate.y, r.estimate.theta);
  const Vec2 position(pose.x(), pose.y());
  std::span<const double> angles, ranges, seen;
  double max_range = 1.0;
  if (m.robots[i].lidar) {
    mask_teammates(m, d, i, nav.masked_ranges);
    nav.masked_tick = d.tick;  // the formation's adaptation reads it too (formation_adapt.cpp)
    const std::size_t begin = m.scan_offset[i], n = m.scan_offset[i + 1] - begin;
    angles = std::span<const double>(m.scan_angles.data() + begin, n);
    ranges = std::span<const double>(nav.masked_ranges.data(), n);
    // The local planner keeps the teammates that cannot give way (pressed against the world
    // within their body margin and the planner's): the leader turning back in a dense forest
    // drove into a follower standing against a trunk. The others are left out: they move with
    // the formation, and seen as fixed bodies the followers holding their places on the ring
    // beside the leader stopped it for good.
    mask_yielding_teammates(m, d, i, nav.pinned_gap_m, nav.local_ranges);
    seen = std::span<const double>(nav.local_ranges.data(), n);
    max_range = m.robots[i].lidar->range_m;
  }
  if (nav.map) {
    nav.map->integrate_scan(pose, angles, ranges, max_range);
    nav.map->to_occupancy_grid(nav.grid);
  }
  const double period = config(m).replan_period;
  const bool due = period > 0.0 && t_s - nav.last_plan_s >= period - 1e-9;
  if (nav.planned_goal != nav.goal || nav.path.status != nav::PlanStatus::found) {
    if (!replan(m, d, position, t_s)) return false;
  } else {
    const std::size_t from = nearest_point(nav.path, position);
    if (due || !nav::path_is_free(nav.grid, nav.used_clearance_m, nav.path, from)) {
      ++nav.replans;
      if (!replan(m, d, position, t_s)) return false;
    }
  }
  // The carrot: the first path point kCarrot_m away, past the nearest one (else the goal).
  const std::size_t from = nearest_point(nav.path, position);
  Vec2 carrot = config(m).goals[nav.goal];
  for (std::size_t k = from; k < nav.path.points.size(); ++k) {
    if ((nav.path.points[k] - position).norm() >= kCarrot_m) {
      carrot = nav.path.points[k];
      break;
    }
  }
  const double c = std::cos(pose.z()), s = std::sin(pose.z());
  const Vec2 rel = carrot - position;
  const Vec2 carrot_robot(c * rel.x() + s * rel.y(), -s * rel.x() + c * rel.y());
  const nav::DwaCommand cmd =
      nav.dwa->choose(r.estimate.v, r.estimate.omega, carrot_robot, angles, seen, max_range);
  nav.v_mps = cmd.v_mps;
  nav.omega_radps = cmd.omega_radps;
  return true;
}

}  // namespace

void setup_navigation(const Model& m, Data& d) {
  if (!m.scenario.leader || !m.scenario.leader->navigation || m.groups.empty()) return;
  const scenario::NavigationConfig& cfg = config(m);
  NavigationRuntime& nav = d.nav;
  nav.leader = m.groups[0].leader;
  const auto i = static_cast<std::size_t>(nav.leader);
  const RobotModel& leader = m.robots[i];
  const auto [lo, hi] = extent(m, i);
  const nav::LogOddsConfig grid_config = nav::covering(lo, hi, cfg.grid_resolution);
  nav::LogOddsGrid empty(grid_config);
  empty.to_occupancy_grid(nav.grid);
  if (cfg.map == scenario::NavigationMap::unknown) {
    nav.map.emplace(std::move(empty));
  } else {
    nav.grid = nav::rasterise(m.world, nav.grid);
  }
  nav.workspace.reserve(nav.grid.width, nav.grid.height);
  const std::size_t cells = nav.grid.cells.size();
  nav.path.cells.reserve(cells);
  nav.path.points.reserve(cells);
  nav.narrow_path.cells.reserve(cells);
  nav.narrow_path.points.reserve(cells);
  if (leader.lidar) {
    nav.masked_ranges.resize(m.scan_offset[i + 1] - m.scan_offset[i]);
    nav.local_ranges.resize(nav.masked_ranges.size());
  }
  nav::DwaConfig dwa;
  dwa.v_max_mps = cfg.max_speed;
  dwa.dt_s = static_cast<double>(decision_ticks(m, i)) * m.scenario.dt.control;
  dwa.horizon_s = std::max(dwa.horizon_s, dwa.dt_s);
  dwa.body_radius_m = leader.params.body_radius;
  nav.dwa.emplace(dwa);
  nav.pinned_gap_m = m.scenario.formation.body_margin + dwa.margin_m;
  nav.drivable_clearance_m = leader.params.body_radius + dwa.margin_m + 2.0 * cfg.grid_resolution;
  // The fallback keeps the path two cells inside the body's reach of a mapped wall, so that the
  // leader's own cell is not blocked when the dynamic window has brought it as close as its
  // safety radius (body + margin from scan points): the local planner keeps it off the walls.
  const double body = leader.params.body_radius;
  nav.fallback_clearance_m = std::max(0.0, body - 2.0 * cfg.grid_resolution);
  nav.preferred_clearance_m = cfg.clearance == scenario::NavigationClearance::formation
                                  ? m.groups[0].target_radius_m + body
                                  : body + dwa.margin_m + kPathMargin_m;
  nav.last_position = Vec2(leader.start.x, leader.start.y);
}

std::optional<NavigationMetrics> navigation_metrics(const Model& m, const Data& d) {
  const NavigationRuntime& nav = d.nav;
  if (nav.leader < 0) return std::nullopt;
  NavigationMetrics out;
  out.goals = static_cast<int>(config(m).goals.size());
  out.goals_reached = nav.goals_reached;
  out.time_to_goal_s = nav.time_to_goal_s >= 0.0 ? nav.time_to_goal_s : std::nan("");
  out.path_length_m = nav.path_length_m;
  out.replans = nav.replans;
  out.min_clearance_m = nav.min_clearance_m;
  // The learned map against the truth; the world is rasterised on it once per call.
  out.map_iou = nav.map ? nav::map_iou(nav.grid, m.world) : std::nan("");
  return out;
}

namespace stages {

bool navigation(const Model& m, Data& d, const StageContext&) {
  NavigationRuntime& nav = d.nav;
  if (nav.leader < 0) return true;
  const auto i = static_cast<std::size_t>(nav.leader);
  RobotData& r = d.robots[i];
  if (r.halted || !r.in_world) return true;  // a fallen leader navigates no more
  const double t_s = static_cast<double>(d.tick) * m.scenario.dt.control;
  const scenario::NavigationConfig& cfg = config(m);
  const Vec2 truth(r.state.x, r.state.y);
  nav.path_length_m += (truth - nav.last_position).norm();
  nav.last_position = truth;
  nav.min_clearance_m = std::min(nav.min_clearance_m,
                                 m.world.signed_distance(truth) - m.robots[i].params.body_radius);
  const Vec2 position(r.estimate.x, r.estimate.y);
  while (nav.goal < cfg.goals.size() &&
         (position - cfg.goals[nav.goal]).norm() <= cfg.goal_tolerance) {
    ++nav.goal;
    ++nav.goals_reached;
    if (nav.goal == cfg.goals.size()) nav.time_to_goal_s = t_s;
  }
  if (nav.goal == cfg.goals.size()) {
    nav.v_mps = nav.omega_radps = 0.0;  // every goal reached: the leader stops where it is
  } else if (d.tick % decision_ticks(m, i) == 0 && !decide(m, d, i, t_s)) {
    return false;
  }
  model::RobotState commanded = r.estimate;
  commanded.v = nav.v_mps;
  commanded.omega = nav.omega_radps;
  const double lookahead = m.robots[i].params.lookahead;
  r.reference.point = model::control_point(commanded, lookahead);
  r.reference.point_velocity = model::control_point_velocity(commanded, lookahead);
  r.reference.point_acceleration = Vec2::Zero();
  r.reference.point_jerk = Vec2::Zero();
  return true;
}

}  // namespace stages
}  // namespace fleetform::sim
