#include "plot/replay_panel.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace fleetform::plot::detail {

using nlohmann::json;

namespace {

bool ends_with(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

/// A unit suffix of a metrics.json key and how its values are shown.
struct Unit {
  std::string_view suffix;  // "_m"
  std::string_view unit;    // "m"
  double scale;             // shown value = value * scale
  const char* format;       // fmt format of the shown value
};
// Times as the figures label them (two decimals), the rest with three significant digits.
constexpr Unit kUnits[] = {
    {"_s", "s", 1.0, "{:.2f}"},          {"_m", "m", 1.0, "{:.3g}"},
    {"_rad", "rad", 1.0, "{:.3g}"},      {"_nm", "N m", 1.0, "{:.3g}"},
    {"_fraction", "%", 100.0, "{:.3g}"},
};

/// The sections in the order the panel shows them; others follow in alphabetical order.
constexpr const char* kSectionOrder[] = {"formation", "tracking", "safety", "slam", "control"};

const Unit* unit_of(std::string_view key) {
  for (const Unit& u : kUnits) {
    if (ends_with(key, u.suffix) && key.size() > u.suffix.size()) return &u;
  }
  return nullptr;
}

/// A number with up to four significant digits and no exponent noise for ordinary values.
std::string plain_number(double v) {
  if (v == std::floor(v) && std::fabs(v) < 1e15) return fmt::format("{:.0f}", v);
  return fmt::format("{:.4g}", v);
}

std::string row(std::string_view label, std::string_view value) {
  return fmt::format("<tr><td>{}</td><td>{}</td></tr>\n", html_escape(label), html_escape(value));
}

/// A robot as metrics.json names it (its name), or by its index in fleet.csv: its name.
std::string robot_name(const RunData& run, const json& index) {
  if (!index.is_number_integer()) return format_metric("", index);
  const auto i = index.get<long long>();
  if (i >= 0 && static_cast<std::size_t>(i) < run.fleet.size() &&
      !run.fleet[static_cast<std::size_t>(i)].name.empty())
    return run.fleet[static_cast<std::size_t>(i)].name;
  return std::to_string(i);
}

json field(const json& o, const char* key) {
  const auto it = o.find(key);
  return it == o.end() ? json(nullptr) : *it;
}

std::string faults_table(const RunData& run, const json& faults) {
  std::string html =
      "<h2>faults</h2>\n<table id=\"ff-faults\">\n<tr><th>robot</th><th>kind</th><th>time</th>"
      "<th>re-formation</th></tr>\n";
  for (const json& f : faults) {
    if (!f.is_object()) continue;
    std::string kind = format_metric("", field(f, "kind"));
    const json successor = field(f, "successor");
    const bool has_successor =
        successor.is_string() || (successor.is_number_integer() && successor.get<long long>() >= 0);
    if (has_successor) kind += " → " + robot_name(run, successor);
    const json reform = field(f, "reformation_time_s");
    html +=
        fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                    html_escape(robot_name(run, field(f, "robot"))), html_escape(kind),
                    html_escape(format_metric("at_s", field(f, "at"))),
                    html_escape(reform.is_null() ? "not re-formed"
                                                 : format_metric("reformation_time_s", reform)));
  }
  return html + "</table>\n";
}

/// Rows of a section; nested objects become "outer inner" labels.
void section_rows(const json& o, const std::string& prefix, std::string& html) {
  for (const auto& [key, value] : o.items()) {
    const std::string label = prefix.empty() ? metric_label(key) : prefix + " " + metric_label(key);
    if (value.is_object())
      section_rows(value, label, html);
    else
      html += row(label, format_metric(key, value));
  }
}

}  // namespace

std::string html_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string metric_label(std::string_view key) {
  if (const Unit* u = unit_of(key)) key.remove_suffix(u->suffix.size());
  std::string label(key);
  for (char& c : label)
    if (c == '_') c = ' ';
  return label;
}

std::string format_metric(std::string_view key, const json& value) {
  if (value.is_null()) return "–";
  if (value.is_boolean()) return value.get<bool>() ? "yes" : "no";
  if (value.is_string()) return value.get<std::string>();
  if ((value.is_number_integer() || value.is_number_unsigned()) && !unit_of(key))
    return value.dump();  // a count
  if (value.is_number()) {
    const double v = value.get<double>();
    if (!std::isfinite(v)) return fmt::format("{}", v);
    if (const Unit* u = unit_of(key)) {
      const double shown = v * u->scale;
      // Three significant digits, but whole numbers rather than an exponent from 1000 on.
      const std::string number = std::fabs(shown) >= 1000.0
                                     ? fmt::format("{:.0f}", shown)
                                     : fmt::format(fmt::runtime(u->format), shown);
      return number + " " + std::string(u->unit);
    }
    return plain_number(v);
  }
  if (value.is_array()) {
    std::string out;
    for (const json& v : value) out += (out.empty() ? "" : ", ") + format_metric(key, v);
    return out;
  }
  return value.dump();
}

std::string metrics_panel_html(const RunData& run) {
  const json& m = run.metrics;
  if (!m.is_object() || m.empty()) return "<p>no metrics.json</p>\n";
  std::string html;
  if (const auto f = m.find("faults"); f != m.end() && f->is_array() && !f->empty())
    html += faults_table(run, *f);
  // The run's own values first (scenario, seed, times, stopped, divergence), then a table per
  // section (a section that is null, e.g. slam without SLAM, is left out).
  std::string run_rows;
  for (const auto& [key, value] : m.items())
    if (!value.is_object() && !value.is_null() && key != "faults")
      run_rows += row(metric_label(key), format_metric(key, value));
  if (!run_rows.empty())
    html += "<h2>run</h2>\n<table class=\"ff-section\" id=\"ff-section-run\">\n" + run_rows +
            "</table>\n";
  std::vector<std::string> sections;
  for (const char* key : kSectionOrder)
    if (const auto it = m.find(key); it != m.end() && it->is_object()) sections.emplace_back(key);
  for (const auto& [key, value] : m.items())
    if (value.is_object() && std::find(sections.begin(), sections.end(), key) == sections.end())
      sections.push_back(key);
  for (const std::string& key : sections) {
    std::string rows;
    section_rows(m[key], "", rows);
    html += fmt::format(
        "<h2>{0}</h2>\n<table class=\"ff-section\" id=\"ff-section-{0}\">\n{1}</table>\n",
        html_escape(key), rows);
  }
  return html;
}

}  // namespace fleetform::plot::detail
