#include "fleetform/slam/log_run.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "fleetform/slam/map_assign.hpp"
#include "fleetform/slam/map_match.hpp"
#include "fleetform/slam/models.hpp"

namespace fleetform::slam {
namespace {

/// The trajectory truth at t (linear in x, y and the wrapped heading difference), or false when
/// t is outside the truth's time span.
bool truth_at(const std::vector<PoseRecord>& truth, double t, Vec3& out) {
  if (truth.empty() || t < truth.front().t_s || t > truth.back().t_s) return false;
  const auto it = std::lower_bound(truth.begin(), truth.end(), t,
                                   [](const PoseRecord& p, double v) { return p.t_s < v; });
  if (it == truth.begin() || it->t_s == t) {
    out = it->pose;
    return true;
  }
  const PoseRecord& b = *it;
  const PoseRecord& a = *(it - 1);
  const double f = (t - a.t_s) / (b.t_s - a.t_s);
  out.head<2>() = a.pose.head<2>() + f * (b.pose.head<2>() - a.pose.head<2>());
  out(2) = wrap_angle(a.pose(2) + f * wrap_angle(b.pose(2) - a.pose(2)));
  return true;
}

void add_stats(UpdateStats& total, const UpdateStats& s) {
  total.updated += s.updated;
  total.created += s.created;
  total.discarded += s.discarded;
  total.dropped += s.dropped;
  total.tentative += s.tentative;
  total.merged += s.merged;
  total.inflated += s.inflated;
}

/// The label-free evaluation: the geometry alone aligns and assigns the entries.
void evaluate_geometric(const SlamLog& log, const EkfSlam& filter, double gate_m,
                        GeometricMetrics& g) {
  if (log.landmark_truth.empty()) return;
  std::vector<Vec2> entries;
  for (int k = 0; k < filter.landmark_count(); ++k) entries.push_back(filter.landmark(k));
  const GeometricMatch match = match_map_geometric(entries, log.landmark_truth, gate_m);
  g.evaluated = true;
  g.gate_m = gate_m;
  g.matched_landmarks = match.matched;
  g.extra_entries = match.extra_entries;
  g.map_rmse_m = match.rmse_m;
  g.alignment = match.alignment;
  if (!log.has_ids) return;
  g.label_disagreements = 0;
  for (int k = 0; k < filter.landmark_count(); ++k) {
    const int truth = match.truth_of_entry[static_cast<std::size_t>(k)];
    const int id = filter.landmark_true_id(k);
    g.label_disagreements += truth >= 0 && id >= 0 && id != truth;
  }
}

void evaluate(const SlamLog& log, const EkfSlam& filter, double gate_m, LogRunResult& result) {
  LogMetrics& m = result.metrics;
  evaluate_geometric(log, filter, gate_m, m.geometric);
  m.map_entries = filter.landmark_count();
  m.true_landmarks = static_cast<int>(log.landmark_ids.size());
  if (log.has_ids) {
    const MapMatch match = match_map(filter, log.landmark_ids.size());
    m.mapped_landmarks = match.mapped();
    m.extra_entries = static_cast<int>(match.extra_entries.size());
    if (!log.landmark_truth.empty()) {
      std::vector<Vec2> from, to;
      for (std::size_t k = 0; k < match.entry_of_true.size(); ++k) {
        if (match.entry_of_true[k] < 0) continue;
        from.push_back(filter.landmark(match.entry_of_true[k]));
        to.push_back(log.landmark_truth[k]);
      }
      if (!from.empty()) {
        m.alignment = align_rigid_2d(from, to);
        double sum = 0.0;
        for (std::size_t k = 0; k < from.size(); ++k) {
          sum += (m.alignment.apply(from[k]) - to[k]).squaredNorm();
        }
        m.map_rmse_m = std::sqrt(sum / static_cast<double>(from.size()));
      }
    }
  }
  double pos = 0.0, head = 0.0, nees = 0.0;
  int with_truth = 0;
  for (const TrajectoryRecord& r : result.trajectory) {
    if (!r.has_truth) continue;
    ++with_truth;
    pos += (r.truth.head<2>() - r.pose.head<2>()).squaredNorm();
    const double dh = wrap_angle(r.truth(2) - r.pose(2));
    head += dh * dh;
    nees += pose_nees(r.truth, r.pose, r.covariance);
  }
  if (with_truth > 0) {
    m.trajectory_rmse_m = std::sqrt(pos / with_truth);
    m.heading_rmse_rad = std::sqrt(head / with_truth);
    m.mean_pose_nees = nees / with_truth;
  }
  if (!result.innovations.empty()) {
    double nis = 0.0;
    for (const TimedInnovation& ti : result.innovations) {
      nis += ti.innovation.nu.dot(ti.innovation.S.ldlt().solve(ti.innovation.nu));
    }
    m.mean_nis = nis / static_cast<double>(result.innovations.size());
  }
}

}  // namespace

void LogRunOptions::validate(ConfigErrors& errors) const {
  require(errors, std::isfinite(half_track_m) && half_track_m > 0.0, "half_track_m",
          "must be > 0 m");
  require(errors, std::isfinite(trajectory_period_s) && trajectory_period_s >= 0.0,
          "trajectory_period_s", "must be >= 0 s");
  require(errors, std::isfinite(match_gate_m) && match_gate_m > 0.0, "match_gate_m",
          "must be > 0 m");
  const std::size_t first = errors.size();
  slam.validate(errors);
  prefix_errors(errors, first, "slam");
}

Vec2 RigidTransform2::apply(const Vec2& p) const {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  return {c * p.x() - s * p.y() + translation.x(), s * p.x() + c * p.y() + translation.y()};
}

RigidTransform2 align_rigid_2d(const std::vector<Vec2>& from, const std::vector<Vec2>& to) {
  if (from.size() != to.size()) {
    throw std::invalid_argument("align_rigid_2d: from and to must have the same size");
  }
  RigidTransform2 T;
  if (from.empty()) return T;
  Vec2 ca = Vec2::Zero(), cb = Vec2::Zero();
  for (std::size_t k = 0; k < from.size(); ++k) {
    ca += from[k];
    cb += to[k];
  }
  ca /= static_cast<double>(from.size());
  cb /= static_cast<double>(from.size());
  // The 2-D Kabsch rotation maximises sum b_k . R a_k = cos(angle) sum dot + sin(angle) sum cross.
  double dot = 0.0, cross = 0.0;
  for (std::size_t k = 0; k < from.size(); ++k) {
    const Vec2 a = from[k] - ca, b = to[k] - cb;
    dot += a.dot(b);
    cross += a.x() * b.y() - a.y() * b.x();
  }
  T.angle_rad = from.size() >= 2 ? std::atan2(cross, dot) : 0.0;
  T.translation = cb - RigidTransform2{T.angle_rad, Vec2::Zero()}.apply(ca);
  return T;
}

LogRunResult run_slam_log(const SlamLog& log, const LogRunOptions& options) {
  ConfigErrors errors;
  options.validate(errors);
  if (!errors.empty()) {
    throw std::invalid_argument("run_slam_log: " + errors.front().key + ": " +
                                errors.front().message);
  }
  LogRunResult result;
  result.config = options.slam;
  double t_start = 0.0;
  if (!log.odometry.empty()) t_start = log.odometry.front().t_s;
  if (!log.detections.empty()) {
    t_start = log.odometry.empty() ? log.detections.front().t_s
                                   : std::min(t_start, log.detections.front().t_s);
  }
  Vec3 initial = Vec3::Zero();
  truth_at(log.trajectory_truth, t_start, initial);
  EkfSlam filter(options.slam, options.half_track_m, initial);
  std::vector<Innovation> innovations;
  filter.record_innovations(&innovations);

  bool holding = false;
  OdometryReading held;
  double t_filter = t_start;
  double t_record = -std::numeric_limits<double>::infinity();
  auto advance = [&](double t) {
    if (holding && t > t_filter) filter.predict(held, t - t_filter);
    t_filter = std::max(t_filter, t);
  };
  auto record = [&](double t) {
    TrajectoryRecord r;
    r.t_s = t;
    r.pose = filter.pose();
    r.covariance = filter.pose_covariance();
    r.has_truth = truth_at(log.trajectory_truth, t, r.truth);
    result.trajectory.push_back(r);
    t_record = t;
  };
  record(t_start);
  std::vector<LandmarkObservation> scan;
  std::size_t io = 0, id = 0;
  while (io < log.odometry.size() || id < log.detections.size()) {
    if (id >= log.detections.size() ||
        (io < log.odometry.size() && log.odometry[io].t_s <= log.detections[id].t_s)) {
      const OdometryRecord& o = log.odometry[io++];
      advance(o.t_s);
      held = o.reading;
      holding = true;
      if (o.t_s - t_record >= options.trajectory_period_s) record(o.t_s);
      continue;
    }
    const double t = log.detections[id].t_s;
    scan.clear();
    while (id < log.detections.size() && log.detections[id].t_s == t) {
      scan.push_back(log.detections[id++].obs);
    }
    advance(t);
    const std::size_t before = innovations.size();
    add_stats(result.metrics.totals, filter.update(scan));
    for (std::size_t k = before; k < innovations.size(); ++k) {
      result.innovations.push_back({t, innovations[k]});
    }
    ++result.metrics.scans;
    result.metrics.detections += static_cast<int>(scan.size());
    record(t);
  }
  filter.record_innovations(nullptr);
  for (int k = 0; k < filter.landmark_count(); ++k) {
    result.map.push_back(
        {filter.landmark(k), filter.landmark_covariance(k), filter.landmark_true_id(k)});
  }
  result.final_mean = filter.mean();
  result.final_covariance = filter.covariance();
  evaluate(log, filter, options.match_gate_m, result);
  return result;
}

NoiseEstimate estimate_noise(const SlamLog& log, const LogRunOptions& options, int max_iterations) {
  NoiseEstimate estimate;
  LogRunOptions run = options;
  constexpr double kDeg = kPi / 180.0;
  for (int pass = 0; pass < max_iterations; ++pass) {
    const LogRunResult r = run_slam_log(log, run);
    ++estimate.iterations;
    estimate.mean_nis = r.metrics.mean_nis;
    if (r.innovations.empty()) break;
    // Covariance matching: E[nu nu^T] = H P H^T + R, and H P H^T = S - R of the run.
    const double br = run.slam.sensor.bearing_noise_deg * kDeg;
    const double r_var = run.slam.sensor.range_noise * run.slam.sensor.range_noise;
    double sum_r = 0.0, sum_b = 0.0;
    for (const TimedInnovation& ti : r.innovations) {
      const Innovation& in = ti.innovation;
      sum_r += in.nu(0) * in.nu(0) - (in.S(0, 0) - r_var);
      sum_b += in.nu(1) * in.nu(1) - (in.S(1, 1) - br * br);
    }
    const double n = static_cast<double>(r.innovations.size());
    const double range_noise = std::sqrt(std::max(sum_r / n, 1e-6));
    const double bearing_deg = std::sqrt(std::max(sum_b / n, (0.01 * kDeg) * (0.01 * kDeg))) / kDeg;
    const double scale = std::clamp(std::sqrt(r.metrics.mean_nis / 2.0), 0.5, 2.0);
    const double odometry = std::min(run.slam.odometry_noise * scale, 0.99);
    auto changed = [](double a, double b) { return std::abs(a - b) > 0.02 * std::abs(b); };
    const bool moved = changed(range_noise, run.slam.sensor.range_noise) ||
                       changed(bearing_deg, run.slam.sensor.bearing_noise_deg) ||
                       changed(odometry, run.slam.odometry_noise);
    run.slam.sensor.range_noise = range_noise;
    run.slam.sensor.bearing_noise_deg = bearing_deg;
    run.slam.odometry_noise = odometry;
    if (!moved) break;
  }
  estimate.config = run.slam;
  return estimate;
}

}  // namespace fleetform::slam
