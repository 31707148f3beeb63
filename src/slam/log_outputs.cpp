#include "fleetform/slam/log_outputs.hpp"

#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>

namespace fleetform::slam {
namespace fs = std::filesystem;
namespace {

std::ofstream open(const fs::path& file) {
  std::ofstream out(file);
  if (!out) throw std::runtime_error("cannot write " + file.string());
  return out;
}

void close(std::ofstream& out, const fs::path& file) {
  out.close();
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

/// A metric that is -1 when the log cannot tell it, as null.
nlohmann::json optional(double v) {
  return v < 0.0 ? nlohmann::json() : nlohmann::json(v);
}

}  // namespace

void write_log_outputs(const fs::path& dir, const SlamLog& log, const LogRunResult& result) {
  fs::create_directories(dir);
  {
    const fs::path file = dir / "map.csv";
    std::ofstream out = open(file);
    out << "entry,x_m,y_m,var_x,cov_xy,var_y,true_id\n";
    for (std::size_t k = 0; k < result.map.size(); ++k) {
      const MapEntryEstimate& e = result.map[k];
      out << fmt::format("{},{},{},{},{},{},", k, e.xy.x(), e.xy.y(), e.covariance(0, 0),
                         e.covariance(0, 1), e.covariance(1, 1));
      if (log.has_ids && e.true_index >= 0) {
        out << log.landmark_ids[static_cast<std::size_t>(e.true_index)];
      }
      out << '\n';
    }
    close(out, file);
  }
  const bool truth = !log.trajectory_truth.empty();
  {
    const fs::path file = dir / "trajectory.csv";
    std::ofstream out = open(file);
    out << "t_s,x_m,y_m,theta_rad,var_x,cov_xy,cov_xtheta,var_y,cov_ytheta,var_theta";
    out << (truth ? ",true_x_m,true_y_m,true_theta_rad\n" : "\n");
    for (const TrajectoryRecord& r : result.trajectory) {
      const Mat3& P = r.covariance;
      out << fmt::format("{},{},{},{},{},{},{},{},{},{}", r.t_s, r.pose(0), r.pose(1), r.pose(2),
                         P(0, 0), P(0, 1), P(0, 2), P(1, 1), P(1, 2), P(2, 2));
      if (truth) {
        if (r.has_truth) {
          out << fmt::format(",{},{},{}", r.truth(0), r.truth(1), r.truth(2));
        } else {
          out << ",,,";
        }
      }
      out << '\n';
    }
    close(out, file);
  }
  {
    const fs::path file = dir / "innovations.csv";
    std::ofstream out = open(file);
    out << "t_s,entry,nu_range_m,nu_bearing_rad,s_rr,s_rb,s_bb,nis\n";
    for (const TimedInnovation& ti : result.innovations) {
      const Innovation& in = ti.innovation;
      out << fmt::format("{},{},{},{},{},{},{},{}\n", ti.t_s, in.entry, in.nu(0), in.nu(1),
                         in.S(0, 0), in.S(0, 1), in.S(1, 1), in.nu.dot(in.S.ldlt().solve(in.nu)));
    }
    close(out, file);
  }
  const LogMetrics& m = result.metrics;
  nlohmann::ordered_json slam;
  slam["source"] = log.source;
  slam["association"] = std::string(to_string(result.config.association));
  slam["scans"] = m.scans;
  slam["detections"] = m.detections;
  slam["odometry_records"] = log.odometry.size();
  slam["skipped_detections"] = log.skipped_detections;
  slam["skipped_before_odometry"] = log.skipped_before_odometry;
  slam["map_entries"] = m.map_entries;
  slam["true_landmarks"] = m.true_landmarks;
  slam["mapped_landmarks"] = log.has_ids ? nlohmann::json(m.mapped_landmarks) : nlohmann::json();
  slam["extra_entries"] = m.extra_entries < 0 ? nlohmann::json() : nlohmann::json(m.extra_entries);
  slam["extra_entries_fraction"] =
      m.extra_entries < 0 || m.true_landmarks == 0
          ? nlohmann::json()
          : nlohmann::json(static_cast<double>(m.extra_entries) / m.true_landmarks);
  slam["map_rmse_m"] = optional(m.map_rmse_m);
  slam["alignment"] = {{"angle_rad", m.alignment.angle_rad},
                       {"x_m", m.alignment.translation.x()},
                       {"y_m", m.alignment.translation.y()}};
  const GeometricMetrics& g = m.geometric;
  if (g.evaluated) {
    slam["geometric"] = {
        {"gate_m", g.gate_m},
        {"matched_landmarks", g.matched_landmarks},
        {"extra_entries", g.extra_entries},
        {"extra_entries_fraction",
         m.true_landmarks == 0
             ? nlohmann::json()
             : nlohmann::json(static_cast<double>(g.extra_entries) / m.true_landmarks)},
        {"map_rmse_m", optional(g.map_rmse_m)},
        {"alignment",
         {{"angle_rad", g.alignment.angle_rad},
          {"x_m", g.alignment.translation.x()},
          {"y_m", g.alignment.translation.y()}}},
        {"label_disagreements",
         g.label_disagreements < 0 ? nlohmann::json() : nlohmann::json(g.label_disagreements)}};
  } else {
    slam["geometric"] = nlohmann::json();
  }
  slam["trajectory_rmse_m"] = optional(m.trajectory_rmse_m);
  slam["heading_rmse_rad"] = optional(m.heading_rmse_rad);
  slam["mean_pose_nees"] = optional(m.mean_pose_nees);
  slam["mean_nis"] = optional(m.mean_nis);
  slam["updates"] = {{"updated", m.totals.updated},     {"created", m.totals.created},
                     {"discarded", m.totals.discarded}, {"dropped", m.totals.dropped},
                     {"tentative", m.totals.tentative}, {"merged", m.totals.merged},
                     {"inflated", m.totals.inflated}};
  const SlamConfig& c = result.config;
  slam["noise"] = {{"odometry_noise", c.odometry_noise},
                   {"odometry_noise_floor", c.odometry_noise_floor},
                   {"odometry_correlation_s", c.odometry_correlation_s},
                   {"range_noise", c.sensor.range_noise},
                   {"bearing_noise_deg", c.sensor.bearing_noise_deg}};
  nlohmann::ordered_json root;
  root["slam"] = slam;
  const fs::path file = dir / "metrics.json";
  std::ofstream out = open(file);
  out << root.dump(2) << '\n';
  close(out, file);
}

}  // namespace fleetform::slam
