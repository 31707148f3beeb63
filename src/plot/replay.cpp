// replay.html: one self-contained page (inline CSS + JS + the run as JSON) that plays the run back
// on a <canvas>. It works from file:// with no network. Large fleets stay responsive because the
// run is decimated in time (at most kMaxFrames frames, fewer for big fleets) and poses are stored
// as delta-encoded integers in mm / mrad.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string_view>

#include "fleetform/io/files.hpp"
#include "fleetform/plot/plot.hpp"
#include "plot/figure_kit.hpp"
#include "plot/replay_columns.hpp"
#include "plot/replay_panel.hpp"
#include "plot/replay_template.hpp"
#include "plot/replay_world.hpp"

namespace fleetform::plot {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr std::size_t kMaxFrames = 600;
constexpr std::size_t kRobotFrameBudget = 300000;  // robots x frames kept in the file
constexpr std::size_t kMaxMessages = 50000;        // messages kept (evenly thinned beyond)

double round_to(double v, double step) {
  return std::isfinite(v) ? std::round(v / step) * step : v;
}

json finite_or_null(double v, double step) {
  return std::isfinite(v) ? json(round_to(v, step)) : json(nullptr);
}

std::string hex_color(int index) {
  int r = 0, g = 0, b = 0;
  detail::color_rgb(index, r, g, b);
  return fmt::format("#{:02x}{:02x}{:02x}", r, g, b);
}

/// Delta-encodes a series as integers of `unit` (1e-3: mm / mrad); missing values repeat the
/// previous (or first) finite value so the decoder needs no NaN handling.
void append_delta(json& out, const std::vector<double>& v, double scale) {
  long long prev = 0;
  double last = 0.0;
  for (double x : v)
    if (std::isfinite(x)) {
      last = x;
      break;
    }
  for (double x : v) {
    if (std::isfinite(x)) last = x;
    const long long q = std::llround(last * scale);
    out.push_back(q - prev);
    prev = q;
  }
}

/// The robot ticks kept as replay frames: at most kMaxFrames, fewer for big fleets so that
/// robots x frames stays within kRobotFrameBudget.
std::vector<std::size_t> replay_frames(const RunData& run) {
  const std::size_t n = run.fleet.size();
  const std::size_t max_frames =
      std::clamp<std::size_t>(kRobotFrameBudget / std::max<std::size_t>(n, 1), 60, kMaxFrames);
  return detail::stride_indices(run.robots.ticks(), max_frames);
}

/// Look-ahead along the heading, measured from the data (0 for a virtual leader whose control
/// point is its position), so the page can place control points without storing them.
double lookahead_m(const RobotSeries& rs, std::size_t i) {
  for (std::size_t k = 0; k < rs.ticks(); ++k) {
    const std::size_t c = rs.at(k, i);
    if (std::isfinite(rs.px[c]) && std::isfinite(rs.x[c]) && std::isfinite(rs.theta[c]))
      return (rs.px[c] - rs.x[c]) * std::cos(rs.theta[c]) +
             (rs.py[c] - rs.y[c]) * std::sin(rs.theta[c]);
  }
  return 0.0;
}

/// One robot's static description: name, role, group, body radius, look-ahead and colour.
json robot_json(const RunData& run, std::size_t i, int color) {
  const RobotInfo& r = run.fleet[i];
  double radius = r.body_radius_m;
  if (!(radius > 0))
    radius = std::isfinite(run.world.body_radius_m) ? run.world.body_radius_m : 0.3;
  return {{"name", r.name},
          {"role", r.role},
          {"group", r.group},
          {"r", r.is_virtual() ? 0.0 : round_to(radius, 1e-3)},
          {"d", round_to(lookahead_m(run.robots, i), 1e-3)},
          {"color", hex_color(color)}};
}

/// One robot's poses at the frames, delta-encoded in mm / mrad.
json pose_json(const RobotSeries& rs, std::size_t i, const std::vector<std::size_t>& frames) {
  std::vector<double> x(frames.size()), y(frames.size()), th(frames.size());
  for (std::size_t j = 0; j < frames.size(); ++j) {
    const std::size_t c = rs.at(frames[j], i);
    x[j] = rs.x[c];
    y[j] = rs.y[c];
    th[j] = rs.theta[c];
  }
  json p = {{"x", json::array()}, {"y", json::array()}, {"th", json::array()}};
  append_delta(p["x"], x, 1e3);
  append_delta(p["y"], y, 1e3);
  append_delta(p["th"], th, 1e3);
  return p;
}

/// "robots" (one description per robot) and "pose" (one pose series per robot). Colours follow
/// the figures: by group for large fleets, else one palette colour per non-virtual robot.
void add_robots(json& d, const RunData& run, const std::vector<std::size_t>& frames) {
  const std::size_t n = run.fleet.size();
  const bool many = n > 20;
  json robots = json::array();
  json pose = json::array();
  int k_color = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const RobotInfo& r = run.fleet[i];
    int color = 0;
    if (many)
      color =
          r.group < 0 ? detail::palette(7) : detail::palette(r.group * 3 + (r.is_leader() ? 1 : 0));
    else
      color = r.is_virtual() ? detail::kForeground : detail::palette(k_color++);
    robots.push_back(robot_json(run, i, color));
    pose.push_back(pose_json(run.robots, i, frames));
  }
  d["robots"] = std::move(robots);
  d["pose"] = std::move(pose);
}

/// For each frame, the nearest earlier row of a time-indexed file with times `t`.
std::vector<std::size_t> rows_for_frames(const RobotSeries& rs,
                                         const std::vector<std::size_t>& frames,
                                         const std::vector<double>& t) {
  std::vector<std::size_t> out;
  std::size_t r = 0;
  for (std::size_t k : frames) {
    while (r + 1 < t.size() && t[r + 1] <= rs.t[k] + 1e-9) ++r;
    out.push_back(r);
  }
  return out;
}

/// Per frame: radius error rms and max, spacing error max, minimum robot distance, in formation
/// (the entries of replay_columns::kFormationRow, in its order).
json formation_json(const FormationSeries& f, const std::vector<std::size_t>& rows) {
  json out = json::array();
  for (std::size_t r : rows)
    out.push_back({finite_or_null(f.radius_error_rms_m[r], 1e-5),
                   finite_or_null(f.radius_error_max_m[r], 1e-5),
                   finite_or_null(f.spacing_error_max_m[r], 1e-5),
                   finite_or_null(f.min_robot_distance_m[r], 1e-4),
                   finite_or_null(f.in_formation[r], 1)});
  return out;
}

/// Per frame: the leader's estimated pose, its 95 % position ellipse, NEES and landmarks mapped
/// (replay_columns::kSlamRow).
json slam_json(const SlamSeries& s, const std::vector<std::size_t>& rows) {
  json out = json::array();
  for (std::size_t r : rows) {
    const Ellipse e = confidence_ellipse_95(s.cov_xx[r], s.cov_xy[r], s.cov_yy[r]);
    out.push_back({finite_or_null(s.x_est[r], 1e-3), finite_or_null(s.y_est[r], 1e-3),
                   finite_or_null(s.theta_est[r], 1e-3), finite_or_null(e.a, 1e-3),
                   finite_or_null(e.b, 1e-3), finite_or_null(e.angle_rad, 1e-3),
                   finite_or_null(s.nees[r], 1e-3), finite_or_null(s.landmarks_mapped[r], 1)});
  }
  return out;
}

/// "landmarks_true" (the world's list, else the true positions in landmarks.csv) and
/// "landmarks_est" (estimates with their 95 % ellipses and ids: replay_columns::kLandmarkRow).
void add_landmarks(json& d, const RunData& run) {
  json lm_true = json::array(), lm_est = json::array();
  for (const auto& [x, y] : run.world.landmarks)
    lm_true.push_back({round_to(x, 1e-3), round_to(y, 1e-3)});
  if (run.landmarks)
    for (const LandmarkRow& l : *run.landmarks) {
      if (run.world.landmarks.empty() && std::isfinite(l.x_true))
        lm_true.push_back({round_to(l.x_true, 1e-3), round_to(l.y_true, 1e-3)});
      if (!std::isfinite(l.x_est) || !std::isfinite(l.y_est)) continue;
      const Ellipse e = confidence_ellipse_95(l.cov_xx, l.cov_xy, l.cov_yy);
      lm_est.push_back({round_to(l.x_est, 1e-3), round_to(l.y_est, 1e-3), finite_or_null(e.a, 1e-3),
                        finite_or_null(e.b, 1e-3), finite_or_null(e.angle_rad, 1e-3), l.id});
    }
  d["landmarks_true"] = std::move(lm_true);
  d["landmarks_est"] = std::move(lm_est);
}

json obstacles_json(const RunData& run) {
  json out = json::array();
  for (const Obstacle& o : run.world.obstacles)
    out.push_back(
        {round_to(o.center.x(), 1e-3), round_to(o.center.y(), 1e-3), round_to(o.radius_m, 1e-3)});
  return out;
}

/// "faults" (replay_columns::kFaultRow) and "outages" (kOutageRow) from events.csv.
void add_events(json& d, const RunData& run) {
  json faults = json::array(), outages = json::array();
  for (const EventRow& e : run.events) {
    if (e.is_fault())
      faults.push_back({round_to(e.t_s, 1e-3), to_string(e.kind), e.robot, e.successor});
    else
      outages.push_back({round_to(e.t_s, 1e-3), finite_or_null(e.t_end_s, 1e-3)});
  }
  if (!faults.empty()) d["faults"] = std::move(faults);
  if (!outages.empty()) d["outages"] = std::move(outages);
}

/// "messages" from messages.csv as parallel arrays (arrival null when lost), thinned evenly to
/// at most kMaxMessages.
void add_messages(json& d, const MessageSeries& m) {
  json sent = json::array(), arrival = json::array(), group = json::array(), leader = json::array();
  for (std::size_t k : detail::stride_indices(m.size(), kMaxMessages)) {
    sent.push_back(round_to(m.t_sent[k], 1e-3));
    arrival.push_back(m.lost[k] ? json(nullptr) : finite_or_null(m.t_arrival[k], 1e-3));
    group.push_back(m.group[k]);
    leader.push_back(m.leader[k]);
  }
  d["messages"] = {{"sent", std::move(sent)},
                   {"arrival", std::move(arrival)},
                   {"group", std::move(group)},
                   {"leader", std::move(leader)}};
}

/// True when the page needs the fault and radio hooks (kReplayEvents).
bool has_events(const RunData& run) {
  return !run.events.empty() || (run.messages && run.messages->size() > 0);
}

/// The whole run as the page's JSON data object.
json replay_data(const RunData& run) {
  const std::vector<std::size_t> frames = replay_frames(run);
  const RobotSeries& rs = run.robots;
  json d;
  d["name"] = run.name;
  d["t"] = json::array();
  for (std::size_t k : frames) d["t"].push_back(round_to(rs.t[k], 1e-3));
  add_robots(d, run, frames);
  if (run.formation && !run.formation->t.empty())
    d["formation"] = formation_json(*run.formation, rows_for_frames(rs, frames, run.formation->t));
  if (run.slam && !run.slam->t.empty())
    d["slam"] = slam_json(*run.slam, rows_for_frames(rs, frames, run.slam->t));
  add_landmarks(d, run);
  d["obstacles"] = obstacles_json(run);
  detail::add_world_layers(d, run);
  d["sensing_range"] = finite_or_null(run.world.sensing_range_m, 1e-3);
  const MapWindow w = compute_map_window(run);
  d["window"] = {w.x_min, w.x_max, w.y_min, w.y_max};
  d["metrics"] = run.metrics;
  detail::replay_columns::add_schema(d);
  add_events(d, run);
  if (run.messages && run.messages->size() > 0) add_messages(d, *run.messages);
  return d;
}

/// The JSON sits inside a <script> element: "</" must not end it early.
std::string script_safe(const std::string& data) {
  std::string safe;
  safe.reserve(data.size() + 16);
  for (std::size_t i = 0; i < data.size(); ++i) {
    if (data[i] == '<' && i + 1 < data.size() && data[i + 1] == '/') {
      safe += "<\\/";
      ++i;
    } else {
      safe += data[i];
    }
  }
  return safe;
}

/// Fills the template's event hooks: with their code when the run has events, else with nothing
/// (the page of a run without events keeps its bytes).
void fill_event_hooks(std::string& html, bool events) {
  for (const detail::ReplayHook& hook : detail::kReplayEvents) {
    const std::size_t at = html.find(hook.marker);
    if (at == std::string::npos) throw std::logic_error("replay template has no event hook");
    html.replace(at, std::string_view(hook.marker).size(), events ? hook.code : "");
  }
}

/// The page: the template with the data, the metrics panel and the (HTML-safe) run name filled in.
std::string replay_html(const std::string& data, const std::string& run_name, bool events,
                        const std::string& metrics_panel) {
  std::string html(detail::kReplayTemplate);
  fill_event_hooks(html, events);
  const std::string marker = "@@FLEETFORM_DATA@@";
  const std::size_t at = html.find(marker);
  if (at == std::string::npos) throw std::logic_error("replay template has no data marker");
  html.replace(at, marker.size(), script_safe(data));
  const std::string metrics_marker = "@@FLEETFORM_METRICS@@";
  const std::size_t mt = html.find(metrics_marker);
  if (mt == std::string::npos) throw std::logic_error("replay template has no metrics marker");
  html.replace(mt, metrics_marker.size(), metrics_panel);
  const std::string title_marker = "@@FLEETFORM_TITLE@@";
  if (const std::size_t tt = html.find(title_marker); tt != std::string::npos) {
    std::string name;
    for (char c : run_name) name += (c == '<' || c == '>' || c == '&') ? '_' : c;
    html.replace(tt, title_marker.size(), name);
  }
  return html;
}

}  // namespace

void write_replay(const fs::path& run_dir) {
  write_replay(load_run(run_dir));
}

void write_replay(const RunData& run) {
  const std::string html = replay_html(replay_data(run).dump(), run.name, has_events(run),
                                       detail::metrics_panel_html(run));
  // io::write_file: a full disk or a failed close is an io::WriteError with the system's reason
  // (the CLI's exit status 4), not a bare "write failed".
  io::write_file(run.dir / "replay.html", html);
}

}  // namespace fleetform::plot
