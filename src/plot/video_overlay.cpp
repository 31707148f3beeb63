// The overlay of a video frame (FrameRenderer): the time, the run's name and speed, recent fault
// labels and sensor outages, and the legend.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "fleetform/common/types.hpp"
#include "plot/figure_kit.hpp"
#include "plot/video_frames.hpp"

namespace fleetform::plot::detail {

namespace {
constexpr double kEps = kEventEps_s;
}  // namespace

/// The time, the run's name and speed, the faults of the last few seconds (also labelled at the
/// robot) and a sensor outage in force, top left on a translucent white box.
void FrameRenderer::draw_overlay(double t_s) {
  std::vector<std::pair<std::string, int>> lines;  // text, kind: 0 plain, 1 fault, 2 outage
  lines.emplace_back(fmt::format("t = {:.2f} s", t_s), 0);
  lines.emplace_back(speed_ == 1.0 ? run_.name : fmt::format("{}   {:g}x", run_.name, speed_), 0);
  std::size_t k = 0;
  for (const EventRow& e : run_.events) {
    if (!e.is_fault()) {
      if (t_s >= e.t_s - kEps && (!std::isfinite(e.t_end_s) || t_s <= e.t_end_s + kEps))
        lines.emplace_back(
            std::isfinite(e.t_end_s)
                ? fmt::format("landmark sensor outage {:.1f}-{:.1f} s", e.t_s, e.t_end_s)
                : fmt::format("landmark sensor outage from {:.1f} s", e.t_s),
            2);
      continue;
    }
    const std::string& label = fault_labels_[k++];
    if (t_s < e.t_s - kEps || t_s > e.t_s + label_s_) continue;
    lines.emplace_back(fmt::format("{:.1f} s  {}", e.t_s, label), 1);
    if (e.robot < 0 || static_cast<std::size_t>(e.robot) >= poses_.size()) continue;
    const Pose& p = poses_[e.robot];
    if (!p.valid) continue;
    // At the robot: the label on a translucent white box, above right of the body.
    const double lu = view_.u(p.x) + 10 * ui_, lv = view_.v(p.y) - 12 * ui_;
    cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
    cairo_set_font_size(cr_, 13 * ui_);
    cairo_text_extents_t ext;
    cairo_text_extents(cr_, label.c_str(), &ext);
    cairo_rectangle(cr_, lu - 2 * ui_, lv - 13 * ui_, ext.x_advance + 4 * ui_, 17 * ui_);
    cairo_set_source_rgba(cr_, 1, 1, 1, 0.8);
    cairo_fill(cr_);
    cairo_set_source_rgb(cr_, kFaultRgb[0] / 255.0, kFaultRgb[1] / 255.0, kFaultRgb[2] / 255.0);
    text(lu, lv, label, 13 * ui_, true);
  }
  const double line_h = 20 * ui_, pad = 6 * ui_;
  double w = 0;
  cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr_, 15 * ui_);
  for (const auto& line : lines) {
    cairo_text_extents_t ext;
    cairo_text_extents(cr_, line.first.c_str(), &ext);
    w = std::max(w, ext.x_advance);
  }
  cairo_rectangle(cr_, 4 * ui_, 4 * ui_, w + 2 * pad, line_h * lines.size() + pad);
  cairo_set_source_rgba(cr_, 1, 1, 1, 0.8);
  cairo_fill(cr_);
  for (std::size_t j = 0; j < lines.size(); ++j) {
    const auto& [s, kind] = lines[j];
    if (kind == 1)
      cairo_set_source_rgb(cr_, kFaultRgb[0] / 255.0, kFaultRgb[1] / 255.0, kFaultRgb[2] / 255.0);
    else if (kind == 2)
      cairo_set_source_rgb(cr_, 0.7, 0.45, 0.0);
    else
      cairo_set_source_rgb(cr_, 0, 0, 0);
    text(4 * ui_ + pad, 4 * ui_ + line_h * (j + 1) - 3 * ui_, s, (j == 0 ? 16 : 13) * ui_,
         j == 0 || kind != 0);
  }
}

/// A small legend, bottom right: what the symbols are (only those the run has).
void FrameRenderer::draw_legend() {
  enum Symbol { kBody, kVirtual, kStopped, kPolygon, kSlam, kObstacle, kLandmark };
  std::vector<std::pair<Symbol, const char*>> entries;
  bool virt = false, bodies = false;
  for (const RobotInfo& r : run_.fleet) (r.is_virtual() ? virt : bodies) = true;
  if (bodies) entries.emplace_back(kBody, "robot, heading");
  if (virt) entries.emplace_back(kVirtual, "virtual leader");
  if (std::any_of(stop_t_.begin(), stop_t_.end(), [](double t) { return std::isfinite(t); }))
    entries.emplace_back(kStopped, "stopped");
  if (!groups_.empty()) entries.emplace_back(kPolygon, "formation");
  if (run_.slam && !run_.slam->t.empty()) entries.emplace_back(kSlam, "SLAM estimate, 95 %");
  if (!run_.world.obstacles.empty()) entries.emplace_back(kObstacle, "obstacle");
  if (!run_.world.landmarks.empty() || run_.landmarks) entries.emplace_back(kLandmark, "landmark");
  if (entries.empty()) return;
  const double size = 12 * ui_, line_h = 18 * ui_, pad = 6 * ui_, sym = 22 * ui_;
  cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr_, size);
  double w = 0;
  for (const auto& e : entries) {
    cairo_text_extents_t ext;
    cairo_text_extents(cr_, e.second, &ext);
    w = std::max(w, ext.x_advance);
  }
  const double box_w = w + sym + 2 * pad, box_h = line_h * entries.size() + pad;
  const double x0 = width_ - box_w - 8 * ui_, y0 = height_ - box_h - 20 * ui_;
  cairo_rectangle(cr_, x0, y0, box_w, box_h);
  cairo_set_source_rgba(cr_, 1, 1, 1, 0.85);
  cairo_fill_preserve(cr_);
  cairo_set_source_rgb(cr_, 0.6, 0.6, 0.6);
  cairo_set_line_width(cr_, ui_);
  cairo_stroke(cr_);
  const Rgb body = colors_.empty() ? Rgb{0.5, 0.5, 0.5} : colors_[0];
  for (std::size_t j = 0; j < entries.size(); ++j) {
    const double cu = x0 + pad + sym / 2 - 2 * ui_, cv = y0 + pad / 2 + line_h * (j + 0.5);
    const double r = 5 * ui_;
    switch (entries[j].first) {
      case kBody:
        cairo_new_sub_path(cr_);
        cairo_arc(cr_, cu, cv, r, 0, 2 * kPi);
        set_rgb(body);
        cairo_fill(cr_);
        cairo_move_to(cr_, cu, cv);
        cairo_line_to(cr_, cu + r, cv);
        cairo_set_source_rgb(cr_, 1, 1, 1);
        cairo_set_line_width(cr_, 1.5 * ui_);
        cairo_stroke(cr_);
        break;
      case kVirtual:
        cairo_move_to(cr_, cu + r, cv);
        cairo_line_to(cr_, cu, cv - r);
        cairo_line_to(cr_, cu - r, cv);
        cairo_line_to(cr_, cu, cv + r);
        cairo_close_path(cr_);
        cairo_set_source_rgb(cr_, 0, 0, 0);
        cairo_fill(cr_);
        break;
      case kStopped:
        cairo_new_sub_path(cr_);
        cairo_arc(cr_, cu, cv, r, 0, 2 * kPi);
        cairo_set_source_rgb(cr_, 180 / 255.0, 180 / 255.0, 180 / 255.0);
        cairo_fill(cr_);
        cairo_move_to(cr_, cu - 0.7 * r, cv - 0.7 * r);
        cairo_line_to(cr_, cu + 0.7 * r, cv + 0.7 * r);
        cairo_move_to(cr_, cu - 0.7 * r, cv + 0.7 * r);
        cairo_line_to(cr_, cu + 0.7 * r, cv - 0.7 * r);
        cairo_set_source_rgb(cr_, 80 / 255.0, 80 / 255.0, 80 / 255.0);
        cairo_set_line_width(cr_, 1.5 * ui_);
        cairo_stroke(cr_);
        break;
      case kPolygon: {
        const double dash[2] = {4 * ui_, 3 * ui_};
        cairo_set_dash(cr_, dash, 2, 0);
        cairo_move_to(cr_, cu - 1.8 * r, cv);
        cairo_line_to(cr_, cu + 1.8 * r, cv);
        cairo_set_source_rgb(cr_, 70 / 255.0, 70 / 255.0, 70 / 255.0);
        cairo_set_line_width(cr_, 1.3 * ui_);
        cairo_stroke(cr_);
        cairo_set_dash(cr_, nullptr, 0, 0);
        break;
      }
      case kSlam:
        cairo_move_to(cr_, cu - 0.6 * r, cv - 0.6 * r);
        cairo_line_to(cr_, cu + 0.6 * r, cv + 0.6 * r);
        cairo_move_to(cr_, cu - 0.6 * r, cv + 0.6 * r);
        cairo_line_to(cr_, cu + 0.6 * r, cv - 0.6 * r);
        cairo_new_sub_path(cr_);
        cairo_save(cr_);
        cairo_translate(cr_, cu, cv);
        cairo_scale(cr_, 1.6 * r, r);
        cairo_arc(cr_, 0, 0, 1, 0, 2 * kPi);
        cairo_restore(cr_);
        cairo_set_source_rgb(cr_, 200 / 255.0, 0, 120 / 255.0);
        cairo_set_line_width(cr_, ui_);
        cairo_stroke(cr_);
        break;
      case kObstacle:
        cairo_new_sub_path(cr_);
        cairo_arc(cr_, cu, cv, r, 0, 2 * kPi);
        cairo_set_source_rgb(cr_, 190 / 255.0, 190 / 255.0, 190 / 255.0);
        cairo_fill_preserve(cr_);
        cairo_set_source_rgb(cr_, 110 / 255.0, 110 / 255.0, 110 / 255.0);
        cairo_set_line_width(cr_, ui_);
        cairo_stroke(cr_);
        break;
      case kLandmark:
        cairo_move_to(cr_, cu - r, cv);
        cairo_line_to(cr_, cu + r, cv);
        cairo_move_to(cr_, cu, cv - r);
        cairo_line_to(cr_, cu, cv + r);
        cairo_set_source_rgb(cr_, 40 / 255.0, 40 / 255.0, 40 / 255.0);
        cairo_set_line_width(cr_, 1.5 * ui_);
        cairo_stroke(cr_);
        break;
    }
    cairo_set_source_rgb(cr_, 0.15, 0.15, 0.15);
    text(x0 + pad + sym, cv + 0.35 * size, entries[j].second, size, false);
  }
}

}  // namespace fleetform::plot::detail
