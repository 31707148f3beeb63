#include "plot/video_frames.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "fleetform/common/types.hpp"
#include "fleetform/plot/plot.hpp"
#include "plot/event_marks.hpp"
#include "plot/figure_kit.hpp"

namespace fleetform::plot {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = detail::kEventEps_s;
/// Fleets above this size are coloured by group and drawn without outlines on small bodies
/// (replay.html's threshold).
constexpr std::size_t kManyRobots = 20;
/// Trail points drawn per frame over the whole fleet; each robot gets its share, at least
/// kMinTrailPoints and at most kMaxTrailPoints (a 1,000-robot frame stays a few ms of stroking).
constexpr std::size_t kTrailPointBudget = 60000;
constexpr std::size_t kMinTrailPoints = 16, kMaxTrailPoints = 600;

/// Colour-map indices of the robots, as replay.html assigns them.
std::vector<int> robot_color_indices(const RunData& run) {
  const bool many = run.fleet.size() > kManyRobots;
  std::vector<int> out;
  out.reserve(run.fleet.size());
  int k = 0;
  for (const RobotInfo& r : run.fleet) {
    if (many)
      out.push_back(r.group < 0 ? detail::palette(7)
                                : detail::palette(r.group * 3 + (r.is_leader() ? 1 : 0)));
    else
      out.push_back(r.is_virtual() ? detail::kForeground : detail::palette(k++));
  }
  return out;
}

double wrap_angle(double a) {
  return std::remainder(a, 2.0 * kPi);
}

/// 2, 5 or 10 times a power of ten, about span / 8 (the replay's grid step).
double nice_step(double span) {
  const double raw = span / 8.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  const double m = raw / p;
  return (m < 2 ? 2 : m < 5 ? 5 : 10) * p;
}

}  // namespace

VideoView video_view(const RunData& run, int width_px, int height_px) {
  const MapWindow w = compute_map_window(run);
  VideoView v;
  v.scale_px_per_m = std::min(width_px / (w.x_max - w.x_min), height_px / (w.y_max - w.y_min));
  v.x0_px = width_px / 2.0 - v.scale_px_per_m * (w.x_min + w.x_max) / 2.0;
  v.y0_px = height_px / 2.0 + v.scale_px_per_m * (w.y_min + w.y_max) / 2.0;
  return v;
}

std::array<std::uint8_t, 3> video_robot_rgb(const RunData& run, std::size_t robot) {
  if (robot >= run.fleet.size())
    throw std::out_of_range(
        fmt::format("video_robot_rgb: robot {} of a fleet of {}", robot, run.fleet.size()));
  int r = 0, g = 0, b = 0;
  detail::color_rgb(robot_color_indices(run)[robot], r, g, b);
  return {static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(b)};
}

namespace detail {

FrameRenderer::FrameRenderer(const RunData& run, const VideoOptions& options)
    : run_(run),
      width_(options.width_px),
      height_(options.height_px),
      ui_(options.height_px / 720.0),
      view_(video_view(run, options.width_px, options.height_px)),
      trail_s_(options.trail_s),
      label_s_(kFaultLabelVideo_s * options.speed),
      speed_(options.speed),
      world_(run) {
  const RobotSeries& rs = run.robots;
  if (rs.ticks() == 0) throw std::invalid_argument("video: the run has no log tick");
  const std::size_t n = run.fleet.size();
  if (rs.n_robots != n)
    throw std::invalid_argument(fmt::format("video: robots.csv has {} robots, fleet.csv {}",
                                            rs.n_robots, run.fleet.size()));

  for (int index : robot_color_indices(run)) {
    int r = 0, g = 0, b = 0;
    color_rgb(index, r, g, b);
    colors_.push_back({r / 255.0, g / 255.0, b / 255.0});
  }
  stop_t_.assign(n, kInf);
  remove_t_.assign(n, kInf);
  join_t_.assign(n, -kInf);
  std::size_t k_fault = 0;
  for (const EventRow& e : run.events) {
    if (!e.is_fault()) continue;
    fault_labels_.push_back(fault_label_with_recovery(run, e, k_fault++));
    if (e.robot < 0 || static_cast<std::size_t>(e.robot) >= n) continue;
    const auto i = static_cast<std::size_t>(e.robot);
    // A lost real robot is drawn as a stopped one: the run treats it so.
    if (e.kind == EventKind::stop || e.kind == EventKind::lost)
      stop_t_[i] = std::min(stop_t_[i], e.t_s);
    if (e.kind == EventKind::remove) remove_t_[i] = std::min(remove_t_[i], e.t_s);
    if (e.kind == EventKind::join) join_t_[i] = e.t_s;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const int g = run.fleet[i].group;
    if (g < 0) continue;
    if (groups_.size() <= static_cast<std::size_t>(g)) groups_.resize(g + 1);
    if (run.fleet[i].is_leader())
      groups_[g].leader = static_cast<int>(i);
    else
      groups_[g].followers.push_back(static_cast<int>(i));
  }

  // Trails pass through every stride-th tick (a fixed grid, so they do not shimmer from frame to
  // frame), the stride chosen so that a trail holds at most its share of the point budget.
  const std::size_t ticks = rs.ticks();
  const double span = rs.t.back() - rs.t.front();
  const double dt_log = ticks > 1 ? span / static_cast<double>(ticks - 1) : 1.0;
  const double window_ticks =
      std::isfinite(trail_s_) && dt_log > 0 ? trail_s_ / dt_log : static_cast<double>(ticks);
  const std::size_t per_robot = std::clamp<std::size_t>(
      kTrailPointBudget / std::max<std::size_t>(n, 1), kMinTrailPoints, kMaxTrailPoints);
  const auto stride = static_cast<std::size_t>(
      std::max(1.0, std::ceil(std::min(window_ticks, static_cast<double>(ticks)) / per_robot)));
  for (std::size_t k = 0; k < ticks; k += stride) trail_ticks_.push_back(k);

  poses_.resize(n);
  polygon_.reserve(n);
  surface_ = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width_, height_);
  cr_ = cairo_create(surface_);
  if (const cairo_status_t status = cairo_status(cr_); status != CAIRO_STATUS_SUCCESS) {
    cairo_destroy(cr_);
    cairo_surface_destroy(surface_);
    throw std::runtime_error(fmt::format("video: cairo cannot make a {}x{} image: {}", width_,
                                         height_, cairo_status_to_string(status)));
  }
}

FrameRenderer::~FrameRenderer() {
  cairo_destroy(cr_);
  cairo_surface_destroy(surface_);
}

const unsigned char* FrameRenderer::pixels() const {
  cairo_surface_flush(surface_);
  return cairo_image_surface_get_data(surface_);
}

int FrameRenderer::stride() const {
  return cairo_image_surface_get_stride(surface_);
}

void FrameRenderer::locate(double t_s) {
  const std::vector<double>& t = run_.robots.t;
  const auto it = std::upper_bound(t.begin(), t.end(), t_s + 1e-9);
  tick_ = it == t.begin() ? 0 : static_cast<std::size_t>(it - t.begin()) - 1;
  alpha_ = 0.0;
  if (tick_ + 1 < t.size() && t[tick_ + 1] > t[tick_])
    alpha_ = std::clamp((t_s - t[tick_]) / (t[tick_ + 1] - t[tick_]), 0.0, 1.0);
}

/// The robot's pose at the current frame: linear between the two log ticks around t (the heading
/// along the shorter arc); the earlier tick's pose alone when the later one is missing.
FrameRenderer::Pose FrameRenderer::pose_at(std::size_t i) const {
  const RobotSeries& rs = run_.robots;
  const std::size_t c0 = rs.at(tick_, i);
  Pose p{rs.x[c0], rs.y[c0], rs.theta[c0], rs.px[c0], rs.py[c0], false};
  if (!std::isfinite(p.theta)) p.theta = 0.0;
  if (!std::isfinite(p.px) || !std::isfinite(p.py)) {
    p.px = p.x;
    p.py = p.y;
  }
  p.valid = std::isfinite(p.x) && std::isfinite(p.y);
  if (!p.valid || alpha_ <= 0.0 || tick_ + 1 >= rs.ticks()) return p;
  const std::size_t c1 = rs.at(tick_ + 1, i);
  if (!std::isfinite(rs.x[c1]) || !std::isfinite(rs.y[c1])) return p;
  const double a = alpha_;
  p.x += a * (rs.x[c1] - p.x);
  p.y += a * (rs.y[c1] - p.y);
  if (std::isfinite(rs.theta[c1])) p.theta += a * wrap_angle(rs.theta[c1] - p.theta);
  if (std::isfinite(rs.px[c1]) && std::isfinite(rs.py[c1])) {
    p.px += a * (rs.px[c1] - p.px);
    p.py += a * (rs.py[c1] - p.py);
  }
  return p;
}

bool FrameRenderer::present(std::size_t i, double t_s) const {
  return t_s >= join_t_[i] - kEps && t_s < remove_t_[i] - kEps;
}

bool FrameRenderer::failed(std::size_t i, double t_s) const {
  return t_s >= stop_t_[i] - kEps;
}

void FrameRenderer::set_rgb(const Rgb& c, double alpha) {
  cairo_set_source_rgba(cr_, c.r, c.g, c.b, alpha);
}

void FrameRenderer::text(double x, double y, const std::string& s, double size_px, bool bold) {
  cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr_, size_px);
  cairo_move_to(cr_, x, y);
  cairo_show_text(cr_, s.c_str());
}

void FrameRenderer::draw(double t_s) {
  t_s = std::clamp(t_s, run_.robots.t.front(), run_.robots.t.back());
  locate(t_s);
  for (std::size_t i = 0; i < poses_.size(); ++i) poses_[i] = pose_at(i);
  cairo_set_operator(cr_, CAIRO_OPERATOR_SOURCE);
  cairo_set_source_rgb(cr_, 1, 1, 1);
  cairo_paint(cr_);
  cairo_set_operator(cr_, CAIRO_OPERATOR_OVER);
  cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr_, CAIRO_LINE_CAP_ROUND);
  draw_grid();
  draw_world();
  draw_trails(t_s);
  draw_polygons(t_s);
  draw_beams(t_s);
  draw_bodies(t_s);
  draw_slam(t_s);
  draw_overlay(t_s);
  draw_legend();
}

void FrameRenderer::draw_grid() {
  const double s = view_.scale_px_per_m;
  const double x0 = -view_.x0_px / s, x1 = (width_ - view_.x0_px) / s;
  const double y1 = view_.y0_px / s, y0 = (view_.y0_px - height_) / s;
  const double step = nice_step(std::max(x1 - x0, y1 - y0));
  if (!(step > 0) || !std::isfinite(step)) return;
  cairo_set_source_rgb(cr_, 0xec / 255.0, 0xec / 255.0, 0xec / 255.0);
  cairo_set_line_width(cr_, std::max(1.0, ui_));
  for (double x = std::ceil(x0 / step) * step; x <= x1; x += step) {
    cairo_move_to(cr_, view_.u(x), 0);
    cairo_line_to(cr_, view_.u(x), height_);
  }
  for (double y = std::ceil(y0 / step) * step; y <= y1; y += step) {
    cairo_move_to(cr_, 0, view_.v(y));
    cairo_line_to(cr_, width_, view_.v(y));
  }
  cairo_stroke(cr_);
  cairo_set_source_rgb(cr_, 0x88 / 255.0, 0x88 / 255.0, 0x88 / 255.0);
  // Labels of the lines; a value within rounding of 0 is written 0 (not -0).
  auto label = [step](double value) {
    return fmt::format("{:g} m", std::abs(value) < 1e-9 * step ? 0.0 : value);
  };
  for (double x = std::ceil(x0 / step) * step; x <= x1; x += step)
    text(view_.u(x) + 2 * ui_, height_ - 4 * ui_, label(x), 11 * ui_, false);
  for (double y = std::ceil(y0 / step) * step; y <= y1; y += step)
    text(2 * ui_, view_.v(y) - 2 * ui_, label(y), 11 * ui_, false);
}

void FrameRenderer::draw_beams(double t_s) {
  if (!world_.has_scans()) return;
  beam_poses_.resize(poses_.size());
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    const bool shown = present(i, t_s) && poses_[i].valid;
    beam_poses_[i] =
        shown ? Vec3(poses_[i].x, poses_[i].y, poses_[i].theta) : Vec3(kNaN, kNaN, kNaN);
  }
  world_.draw_beams(cr_, view_, ui_, t_s, beam_poses_);
}

void FrameRenderer::draw_world() {
  world_.draw_geometry(cr_, view_, ui_);
  const double s = view_.scale_px_per_m;
  for (const Obstacle& o : run_.world.obstacles) {
    cairo_new_sub_path(cr_);
    cairo_arc(cr_, view_.u(o.center.x()), view_.v(o.center.y()), o.radius_m * s, 0, 2 * kPi);
    cairo_set_source_rgb(cr_, 190 / 255.0, 190 / 255.0, 190 / 255.0);
    cairo_fill_preserve(cr_);
    cairo_set_source_rgb(cr_, 110 / 255.0, 110 / 255.0, 110 / 255.0);
    cairo_set_line_width(cr_, ui_);
    cairo_stroke(cr_);
  }
  // True landmarks: + (from scenario.yaml, else the true positions in landmarks.csv).
  auto plus = [&](double x, double y, double h) {
    const double u = view_.u(x), v = view_.v(y);
    cairo_move_to(cr_, u - h, v);
    cairo_line_to(cr_, u + h, v);
    cairo_move_to(cr_, u, v - h);
    cairo_line_to(cr_, u, v + h);
  };
  cairo_set_source_rgb(cr_, 40 / 255.0, 40 / 255.0, 40 / 255.0);
  cairo_set_line_width(cr_, 1.5 * ui_);
  for (const auto& [x, y] : run_.world.landmarks) plus(x, y, 5 * ui_);
  if (run_.world.landmarks.empty() && run_.landmarks)
    for (const LandmarkRow& l : *run_.landmarks)
      if (std::isfinite(l.x_true) && std::isfinite(l.y_true)) plus(l.x_true, l.y_true, 5 * ui_);
  cairo_stroke(cr_);
  if (!run_.landmarks) return;
  // The SLAM map (landmarks.csv, the final estimates): x with its 95 % ellipse.
  cairo_set_source_rgb(cr_, 200 / 255.0, 0, 120 / 255.0);
  cairo_set_line_width(cr_, ui_);
  for (const LandmarkRow& l : *run_.landmarks) {
    if (!std::isfinite(l.x_est) || !std::isfinite(l.y_est)) continue;
    const double u = view_.u(l.x_est), v = view_.v(l.y_est), h = 4 * ui_;
    cairo_move_to(cr_, u - h, v - h);
    cairo_line_to(cr_, u + h, v + h);
    cairo_move_to(cr_, u - h, v + h);
    cairo_line_to(cr_, u + h, v - h);
    const Ellipse e = confidence_ellipse_95(l.cov_xx, l.cov_xy, l.cov_yy);
    if (std::isfinite(e.a) && std::isfinite(e.b)) {
      cairo_new_sub_path(cr_);
      cairo_save(cr_);
      cairo_translate(cr_, u, v);
      cairo_rotate(cr_, -e.angle_rad);
      cairo_scale(cr_, std::max(e.a * view_.scale_px_per_m, 0.5),
                  std::max(e.b * view_.scale_px_per_m, 0.5));
      cairo_arc(cr_, 0, 0, 1, 0, 2 * kPi);
      cairo_restore(cr_);
    }
  }
  cairo_stroke(cr_);
}

void FrameRenderer::draw_trails(double t_s) {
  const RobotSeries& rs = run_.robots;
  const double t_from = std::isfinite(trail_s_) ? t_s - trail_s_ : -kInf;
  const std::size_t k_from =
      static_cast<std::size_t>(std::lower_bound(rs.t.begin(), rs.t.end(), t_from) - rs.t.begin());
  const auto first = std::lower_bound(trail_ticks_.begin(), trail_ticks_.end(), k_from);
  const bool many = run_.fleet.size() > kManyRobots;
  cairo_set_line_width(cr_, (many ? 1.0 : 1.6) * ui_);
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    if (!present(i, t_s) || !poses_[i].valid) continue;
    bool pen_down = false;
    for (auto it = first; it != trail_ticks_.end() && *it <= tick_; ++it) {
      const std::size_t c = rs.at(*it, i);
      if (!std::isfinite(rs.x[c]) || !std::isfinite(rs.y[c])) {
        pen_down = false;
        continue;
      }
      if (pen_down)
        cairo_line_to(cr_, view_.u(rs.x[c]), view_.v(rs.y[c]));
      else
        cairo_move_to(cr_, view_.u(rs.x[c]), view_.v(rs.y[c]));
      pen_down = true;
    }
    if (!pen_down) continue;
    cairo_line_to(cr_, view_.u(poses_[i].x), view_.v(poses_[i].y));
    if (failed(i, t_s))
      cairo_set_source_rgb(cr_, 180 / 255.0, 180 / 255.0, 180 / 255.0);
    else
      set_rgb(colors_[i]);
    cairo_stroke(cr_);
  }
}

void FrameRenderer::draw_polygons(double t_s) {
  const double dash[2] = {6 * ui_, 4 * ui_};
  cairo_set_dash(cr_, dash, 2, 0);
  cairo_set_source_rgb(cr_, 70 / 255.0, 70 / 255.0, 70 / 255.0);
  cairo_set_line_width(cr_, 1.3 * ui_);
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    int leader = groups_[g].leader;
    // A fallen leader's successor leads from the fault on (events.csv "successor").
    for (const EventRow& e : run_.events)
      if (e.is_fault() && e.successor >= 0 && e.t_s <= t_s + kEps && e.robot >= 0 &&
          static_cast<std::size_t>(e.robot) < run_.fleet.size() &&
          run_.fleet[e.robot].group == static_cast<int>(g))
        leader = e.successor;
    polygon_.clear();
    for (int f : groups_[g].followers) {
      const auto i = static_cast<std::size_t>(f);
      if (f == leader || !present(i, t_s) || failed(i, t_s) || !poses_[i].valid) continue;
      polygon_.emplace_back(poses_[i].px, poses_[i].py);
    }
    if (polygon_.size() < 2) continue;
    double cx = 0, cy = 0;
    if (leader >= 0 && poses_[leader].valid) {
      cx = poses_[leader].px;
      cy = poses_[leader].py;
    } else {
      for (const auto& [x, y] : polygon_) {
        cx += x / polygon_.size();
        cy += y / polygon_.size();
      }
    }
    std::sort(polygon_.begin(), polygon_.end(), [cx, cy](const auto& a, const auto& b) {
      return std::atan2(a.second - cy, a.first - cx) < std::atan2(b.second - cy, b.first - cx);
    });
    for (std::size_t j = 0; j < polygon_.size(); ++j) {
      const double u = view_.u(polygon_[j].first), v = view_.v(polygon_[j].second);
      if (j == 0)
        cairo_move_to(cr_, u, v);
      else
        cairo_line_to(cr_, u, v);
    }
    if (polygon_.size() > 2) cairo_close_path(cr_);
    cairo_stroke(cr_);
  }
  cairo_set_dash(cr_, nullptr, 0, 0);
}

void FrameRenderer::draw_bodies(double t_s) {
  const bool many = run_.fleet.size() > kManyRobots;
  const double s = view_.scale_px_per_m;
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    const Pose& p = poses_[i];
    if (!p.valid || !present(i, t_s)) continue;
    const RobotInfo& r = run_.fleet[i];
    const double u = view_.u(p.x), v = view_.v(p.y);
    if (r.is_virtual()) {  // a reference point: a black diamond
      const double h = 7 * ui_;
      cairo_move_to(cr_, u + h, v);
      cairo_line_to(cr_, u, v - h);
      cairo_line_to(cr_, u - h, v);
      cairo_line_to(cr_, u, v + h);
      cairo_close_path(cr_);
      cairo_set_source_rgb(cr_, 0, 0, 0);
      cairo_fill(cr_);
      continue;
    }
    double radius_m = r.body_radius_m;
    if (!(radius_m > 0))
      radius_m = std::isfinite(run_.world.body_radius_m) ? run_.world.body_radius_m : 0.3;
    const double R = std::max(radius_m * s, 2 * ui_);
    cairo_new_sub_path(cr_);
    cairo_arc(cr_, u, v, R, 0, 2 * kPi);
    if (failed(i, t_s)) {  // stopped: grey with a dark cross
      cairo_set_source_rgb(cr_, 180 / 255.0, 180 / 255.0, 180 / 255.0);
      cairo_fill(cr_);
      const double h = 0.7 * R;
      cairo_move_to(cr_, u - h, v - h);
      cairo_line_to(cr_, u + h, v + h);
      cairo_move_to(cr_, u - h, v + h);
      cairo_line_to(cr_, u + h, v - h);
      cairo_set_source_rgb(cr_, 80 / 255.0, 80 / 255.0, 80 / 255.0);
      cairo_set_line_width(cr_, std::max(1.5 * ui_, 0.15 * R));
      cairo_stroke(cr_);
      continue;
    }
    set_rgb(colors_[i]);
    if (many && R <= 4 * ui_) {  // a small body of a big fleet: the disc only
      cairo_fill(cr_);
      continue;
    }
    cairo_fill_preserve(cr_);
    cairo_set_source_rgba(cr_, 0, 0, 0, 0.7);
    cairo_set_line_width(cr_, ui_);
    cairo_stroke(cr_);
    cairo_move_to(cr_, u, v);
    cairo_line_to(cr_, u + R * std::cos(p.theta), v - R * std::sin(p.theta));
    cairo_set_source_rgb(cr_, 1, 1, 1);
    cairo_set_line_width(cr_, std::max(1.5 * ui_, 0.12 * R));
    cairo_stroke(cr_);
  }
}

void FrameRenderer::draw_slam(double t_s) {
  if (!run_.slam || run_.slam->t.empty()) return;
  const SlamSeries& sl = *run_.slam;
  const auto it = std::upper_bound(sl.t.begin(), sl.t.end(), t_s + 1e-9);
  if (it == sl.t.begin()) return;
  const auto r = static_cast<std::size_t>(it - sl.t.begin()) - 1;
  if (!std::isfinite(sl.x_est[r]) || !std::isfinite(sl.y_est[r])) return;
  const double u = view_.u(sl.x_est[r]), v = view_.v(sl.y_est[r]), h = 6 * ui_;
  cairo_set_source_rgb(cr_, 200 / 255.0, 0, 120 / 255.0);
  cairo_set_line_width(cr_, 1.5 * ui_);
  cairo_move_to(cr_, u - h, v - h);
  cairo_line_to(cr_, u + h, v + h);
  cairo_move_to(cr_, u - h, v + h);
  cairo_line_to(cr_, u + h, v - h);
  if (std::isfinite(sl.theta_est[r])) {
    cairo_move_to(cr_, u, v);
    cairo_line_to(cr_, u + 14 * ui_ * std::cos(sl.theta_est[r]),
                  v - 14 * ui_ * std::sin(sl.theta_est[r]));
  }
  const Ellipse e = confidence_ellipse_95(sl.cov_xx[r], sl.cov_xy[r], sl.cov_yy[r]);
  if (std::isfinite(e.a) && std::isfinite(e.b)) {
    cairo_new_sub_path(cr_);
    cairo_save(cr_);
    cairo_translate(cr_, u, v);
    cairo_rotate(cr_, -e.angle_rad);
    cairo_scale(cr_, std::max(e.a * view_.scale_px_per_m, 0.5),
                std::max(e.b * view_.scale_px_per_m, 0.5));
    cairo_arc(cr_, 0, 0, 1, 0, 2 * kPi);
    cairo_restore(cr_);
  }
  cairo_stroke(cr_);
}

}  // namespace detail
}  // namespace fleetform::plot
