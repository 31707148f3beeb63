#pragma once
// The output folder of `fleetform slam` (docs/slam.md): map.csv, trajectory.csv, innovations.csv
// and metrics.json.
#include <filesystem>

#include "fleetform/slam/log_run.hpp"

namespace fleetform::slam {

/// Writes dir/map.csv (`entry,x_m,y_m,var_x,cov_xy,var_y,true_id`), dir/trajectory.csv (`t_s,
/// x_m, y_m, theta_rad`, the six upper-triangle covariance entries, and `true_x_m, true_y_m,
/// true_theta_rad` when the log has trajectory truth), dir/innovations.csv (`t_s,entry,
/// nu_range_m,nu_bearing_rad,s_rr,s_rb,s_bb,nis`) and dir/metrics.json (`slam: {...}`, null for
/// what the log's truth cannot tell). Creates dir. true_id is the user id (SlamLog::landmark_ids)
/// of the detection that created the entry, empty when the log has no ids.
/// @throws std::runtime_error if a file cannot be written.
void write_log_outputs(const std::filesystem::path& dir, const SlamLog& log,
                       const LogRunResult& result);

}  // namespace fleetform::slam
