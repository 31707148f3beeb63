#pragma once
// Faults and sensor outages (events.csv) on the run figures: dashed vertical lines with a short
// label on the time series, shaded outage intervals on the SLAM figures, and markers at the
// robots' positions on the map. Every function draws nothing for a run without events, so such
// runs keep exactly the figures they had before. Private to fleetform_plot.
#include <string>
#include <vector>

#include "fleetform/plot/run_data.hpp"
#include "plot/figure_kit.hpp"

namespace fleetform::plot::detail {

/// "F2 stop", "L stop → F1": the robot's short name (leader → L, followerN → FN, other names
/// as they are) and the kind, with a leader's successor.
std::string fault_label(const RunData& run, const EventRow& fault);

/// fault_label with the recovery from metrics.json: "F2 stop · re-formed 5.1 s" (or "· not
/// re-formed"); `index` counts the faults of events.csv from 0.
std::string fault_label_with_recovery(const RunData& run, const EventRow& fault, std::size_t index);

/// Dashed vertical lines at the faults within the current window (plwind), drawn over its whole
/// height. Call before the series so that they stay on top.
void draw_fault_lines(Page& page, const RunData& run);
/// The labels of those lines near the top of the current window, on a white box, staggered when
/// they crowd. Call last (after the legend), so that nothing hides them.
void draw_fault_labels(Page& page, const RunData& run);

/// Shades every sensor outage, clipped to the current window. Call before the series so that
/// they stay on top.
void shade_outages(Page& page, const RunData& run);

/// Legend entries for what draw_fault_lines / shade_outages drew (nothing without events).
void add_event_legend(const RunData& run, bool outages, std::vector<LegendEntry>& legend);

/// Map: a × (stop, remove) or ○ (join) at the robot's axle at the fault time, with its label;
/// `size_m` is the marker's half-size in metres. Appends their legend entries.
void draw_fault_markers(Page& page, const RunData& run, double size_m,
                        std::vector<LegendEntry>& legend);

/// True when the robot was removed by a fault (the map then draws no end pose for it).
bool removed_by_fault(const RunData& run, std::size_t robot);

}  // namespace fleetform::plot::detail
