#pragma once
// The "Run metrics" panel of replay.html, written as HTML by the library (not by the page's
// script), so the page reads like a report: the faults as a table (robot, kind, time,
// re-formation time) and metrics.json grouped by section, each value with its unit and rounded as
// the figures' labels are.
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "fleetform/plot/run_data.hpp"

namespace fleetform::plot::detail {

/// One metric value as the panel shows it: `key` is its metrics.json name, whose suffix gives the
/// unit (_m: m, _s: s, _rad: rad, _nm: N m, _fraction: %), e.g.
/// ("time_to_formation_s", 10.050000000000004)
/// -> "10.05 s", ("collisions", 0) -> "0", null -> "–", true -> "yes".
std::string format_metric(std::string_view key, const nlohmann::json& value);

/// "time to formation" for "time_to_formation_s": the key without its unit, '_' as spaces.
std::string metric_label(std::string_view key);

/// The panel's HTML: the faults table (when metrics.json has faults) and one table per section
/// of metrics.json (run, formation, tracking, safety, slam, control, ...). Text is HTML-escaped.
std::string metrics_panel_html(const RunData& run);

/// `text` with &, <, >, " escaped for HTML.
std::string html_escape(std::string_view text);

}  // namespace fleetform::plot::detail
