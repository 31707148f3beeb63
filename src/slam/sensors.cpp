#include "fleetform/slam/sensors.hpp"

#include <cmath>

namespace fleetform::slam {

OdometryReading measure_odometry(double v_true, double omega_true, double half_track_m,
                                 const SlamConfig& config, Rng& rng) {
  const double u_right = v_true + half_track_m * omega_true;
  const double u_left = v_true - half_track_m * omega_true;
  // Draw order fixed (right: relative, floor; left: relative, floor) for determinism.
  const double n_rr = rng.normal();
  const double n_rf = rng.normal();
  const double n_lr = rng.normal();
  const double n_lf = rng.normal();
  const double m_right =
      u_right * (1.0 + config.odometry_noise * n_rr) + config.odometry_noise_floor * n_rf;
  const double m_left =
      u_left * (1.0 + config.odometry_noise * n_lr) + config.odometry_noise_floor * n_lf;
  return {0.5 * (m_right + m_left), (m_right - m_left) / (2.0 * half_track_m)};
}

void sense_landmarks(const Vec3& true_pose, std::span<const Vec2> landmarks,
                     const RangeBearingSensorConfig& sensor, Rng& rng,
                     std::vector<LandmarkObservation>& out) {
  out.clear();
  const double half_fov = 0.5 * sensor.fov_deg * kPi / 180.0;
  const double bearing_std = sensor.bearing_noise_deg * kPi / 180.0;
  const bool full_circle = sensor.fov_deg >= 360.0;
  for (std::size_t i = 0; i < landmarks.size(); ++i) {
    const double dx = landmarks[i](0) - true_pose(0);
    const double dy = landmarks[i](1) - true_pose(1);
    const double range = std::hypot(dx, dy);
    if (range > sensor.range || range <= 0.0) continue;
    const double bearing = wrap_angle(std::atan2(dy, dx) - true_pose(2));
    if (!full_circle && std::abs(bearing) > half_fov) continue;
    LandmarkObservation obs;
    obs.range_m = range + sensor.range_noise * rng.normal();
    obs.bearing_rad = wrap_angle(bearing + bearing_std * rng.normal());
    obs.true_id = static_cast<int>(i);
    out.push_back(obs);
  }
}

std::vector<Vec2> generate_landmarks(int count, const Vec2& lo, const Vec2& hi,
                                     double min_separation_m, Rng& rng) {
  std::vector<Vec2> landmarks;
  if (count <= 0) return landmarks;
  landmarks.reserve(static_cast<std::size_t>(count));
  const double min_sq = min_separation_m * min_separation_m;
  const long max_draws = 1000L * count;
  for (long draw = 0; draw < max_draws && static_cast<int>(landmarks.size()) < count; ++draw) {
    const Vec2 candidate(rng.uniform(lo(0), hi(0)), rng.uniform(lo(1), hi(1)));
    bool far_enough = true;
    for (const Vec2& other : landmarks) {
      if ((other - candidate).squaredNorm() < min_sq) {
        far_enough = false;
        break;
      }
    }
    if (far_enough) landmarks.push_back(candidate);
  }
  return landmarks;
}

}  // namespace fleetform::slam
