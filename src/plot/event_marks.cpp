#include "plot/event_marks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>

namespace fleetform::plot::detail {

namespace {

constexpr double kTwoPi = 6.283185307179586;

/// leader → L, leader2 → L2, follower3 → F3, follower1-2 → F1-2; any other name as it is.
std::string short_name(const std::string& name) {
  for (const auto& [prefix, letter] : {std::pair{"leader", "L"}, std::pair{"follower", "F"}}) {
    const std::string p(prefix);
    if (name.rfind(p, 0) != 0) continue;
    const std::string rest = name.substr(p.size());
    const bool numbered = std::all_of(rest.begin(), rest.end(), [](char c) {
      return std::isdigit(static_cast<unsigned char>(c)) || c == '-';
    });
    if (numbered) return letter + rest;
  }
  return name;
}

std::string robot_short_name(const RunData& run, int robot) {
  if (robot < 0 || static_cast<std::size_t>(robot) >= run.fleet.size()) return "?";
  const std::string& name = run.fleet[static_cast<std::size_t>(robot)].name;
  return escape(short_name(name.empty() ? fmt::format("robot{}", robot) : name));
}

bool any_fault(const RunData& run) {
  return std::any_of(run.events.begin(), run.events.end(),
                     [](const EventRow& e) { return e.is_fault(); });
}

bool any_outage(const RunData& run) {
  return std::any_of(run.events.begin(), run.events.end(),
                     [](const EventRow& e) { return !e.is_fault(); });
}

/// The robots.csv tick at or after t (the last tick if t is past the end).
std::size_t tick_at_or_after(const RobotSeries& rs, double t) {
  const auto it = std::lower_bound(rs.t.begin(), rs.t.end(), t - 1e-9);
  return std::min<std::size_t>(static_cast<std::size_t>(it - rs.t.begin()), rs.ticks() - 1);
}

/// Characters of a UTF-8 text (the bytes that do not continue a character).
std::size_t glyphs(const std::string& text) {
  return static_cast<std::size_t>(std::count_if(text.begin(), text.end(), [](char c) {
    return (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  }));
}

}  // namespace

std::string fault_label(const RunData& run, const EventRow& fault) {
  std::string label = robot_short_name(run, fault.robot) + " " + to_string(fault.kind);
  if (fault.successor >= 0) label += " → " + robot_short_name(run, fault.successor);
  return label;
}

std::string fault_label_with_recovery(const RunData& run, const EventRow& fault,
                                      std::size_t index) {
  std::string label = fault_label(run, fault);
  const FaultRecovery r = fault_recovery(run, index);
  if (!r.known) return label;
  if (std::isfinite(r.reformation_s))
    return label + fmt::format(" · re-formed {:.1f} s", r.reformation_s);
  return label + " · not re-formed";
}

void draw_fault_lines(Page& page, const RunData& run) {
  if (!any_fault(run)) return;
  plstream& s = page.s();
  PLFLT x0, x1, y0, y1;
  s.gvpw(x0, x1, y0, y1);
  s.col0(kFault);
  s.lsty(2);
  s.width(page.lw(2.0));
  for (const EventRow& e : run.events)
    if (e.is_fault() && e.t_s >= x0 && e.t_s <= x1) s.join(e.t_s, y0, e.t_s, y1);
  s.lsty(1);
  s.col0(kForeground);
}

void draw_fault_labels(Page& page, const RunData& run) {
  if (!any_fault(run)) return;
  plstream& s = page.s();
  PLFLT x0, x1, y0, y1, vx0, vx1, vy0, vy1, px0, px1, py0, py1;
  s.gvpw(x0, x1, y0, y1);
  s.gvpd(vx0, vx1, vy0, vy1);
  s.gspa(px0, px1, py0, py1);  // the subpage in mm: world units per mm of the text
  const double world_per_mm_x = (x1 - x0) / ((px1 - px0) * (vx1 - vx0));
  const double world_per_mm_y = (y1 - y0) / ((py1 - py0) * (vy1 - vy0));
  s.schr(0.0, 0.8 * 1.15 * page.font_scale());
  PLFLT default_mm, height_mm;
  s.gchr(default_mm, height_mm);
  const double span = x1 - x0;
  int row = 0;
  double previous_end = -1e300;  // where the last label (on row `row`) ends, world units
  std::size_t index = 0;         // of the fault among the faults of events.csv
  for (const EventRow& e : run.events) {
    if (!e.is_fault()) continue;
    const std::size_t k = index++;
    if (e.t_s < x0 || e.t_s > x1) continue;
    const std::string label = fault_label_with_recovery(run, e, k);
    // A white box behind the text keeps it readable over curves and the legend.
    // PLplot 5.15 exposes no text measure: a sans-serif character is about 0.65 of its height
    // wide (a little more than the average, so the box is never short).
    const double w = (0.65 * height_mm * static_cast<double>(glyphs(label)) + 1.0) * world_per_mm_x;
    const double h = 0.75 * height_mm * world_per_mm_y;
    const double pad = 0.5 * world_per_mm_x;
    // Right of its line, or left of it where it would leave the axis.
    const bool left = e.t_s + 0.006 * span + w > x1;
    const double start = left ? e.t_s - 0.006 * span - w : e.t_s + 0.006 * span;
    // A label that would overlap the previous one goes one row lower (three rows, then round).
    row = start < previous_end ? (row + 1) % 3 : 0;
    previous_end = start + w;
    const double y = y1 - (0.07 + 0.07 * row) * (y1 - y0);
    PLFLT bx[4] = {start - pad, start - pad + w, start - pad + w, start - pad},
          by[4] = {y - h, y - h, y + h, y + h};
    s.col0(kBackground);
    s.fill(4, bx, by);
    s.col0(kFault);
    s.ptex(start, y, 1.0, 0.0, 0.0, label.c_str());
  }
  s.schr(0.0, 1.15 * page.font_scale());
  s.col0(kForeground);
}

void shade_outages(Page& page, const RunData& run) {
  if (!any_outage(run)) return;
  plstream& s = page.s();
  PLFLT x0, x1, y0, y1;
  s.gvpw(x0, x1, y0, y1);
  s.col0(kOutage);
  for (const EventRow& e : run.events) {
    if (e.is_fault()) continue;
    const double a = std::max<double>(e.t_s, x0);
    const double b = std::min<double>(std::isfinite(e.t_end_s) ? e.t_end_s : x1, x1);
    if (!(a < b)) continue;
    PLFLT px[4] = {a, b, b, a}, py[4] = {y0, y0, y1, y1};
    s.fill(4, px, py);
  }
  // The shading covers the grid; the frame is drawn again on top.
  s.col0(kForeground);
  s.width(page.lw(1.5));
  s.box("bc", 0.0, 0, "bc", 0.0, 0);
  s.width(page.lw(1.0));
}

void add_event_legend(const RunData& run, bool outages, std::vector<LegendEntry>& legend) {
  if (any_fault(run)) legend.push_back({LegendEntry::kLine, kFault, 2, 2.0, "fault"});
  if (outages && any_outage(run))
    legend.push_back({LegendEntry::kBox, kOutage, 1, 1.0, "sensor outage"});
}

void draw_fault_markers(Page& page, const RunData& run, double size_m,
                        std::vector<LegendEntry>& legend) {
  const RobotSeries& rs = run.robots;
  if (!any_fault(run) || rs.ticks() == 0) return;
  plstream& s = page.s();
  bool cross = false, circle = false;
  for (const EventRow& e : run.events) {
    if (!e.is_fault()) continue;
    const std::size_t c = rs.at(tick_at_or_after(rs, e.t_s), static_cast<std::size_t>(e.robot));
    const double x = rs.x[c], y = rs.y[c];
    if (!std::isfinite(x) || !std::isfinite(y)) continue;
    s.col0(kFault);
    s.lsty(1);
    s.width(page.lw(2.2));
    const double h = size_m;
    if (e.kind == EventKind::join) {
      circle = true;
      std::vector<double> cx(49), cy(49);
      for (int k = 0; k <= 48; ++k) {
        cx[k] = x + h * std::cos(kTwoPi * k / 48);
        cy[k] = y + h * std::sin(kTwoPi * k / 48);
      }
      s.line(49, cx.data(), cy.data());
    } else {
      cross = true;
      s.join(x - h, y - h, x + h, y + h);
      s.join(x - h, y + h, x + h, y - h);
    }
    s.schr(0.0, 0.75 * 1.15 * page.font_scale());
    s.ptex(x + 1.3 * h, y + 1.3 * h, 1.0, 0.0, 0.0, fault_label(run, e).c_str());
    s.schr(0.0, 1.15 * page.font_scale());
  }
  s.col0(kForeground);
  if (cross)
    legend.push_back({LegendEntry::kSymbol, kFault, 1, 1.0, "fault: stop / remove", "×", 1.4});
  if (circle) legend.push_back({LegendEntry::kSymbol, kFault, 1, 1.0, "fault: join", "○", 1.4});
}

bool removed_by_fault(const RunData& run, std::size_t robot) {
  return std::any_of(run.events.begin(), run.events.end(), [&](const EventRow& e) {
    return e.kind == EventKind::remove && e.robot == static_cast<int>(robot);
  });
}

}  // namespace fleetform::plot::detail
