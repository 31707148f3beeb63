#include "fleetform/slam/slam_config.hpp"

#include <cmath>
#include <string>

namespace fleetform::slam {
bool RangeBearingSensorConfig::in_outage(double t_s) const {
  for (const Vec2& o : outages) {
    if (t_s >= o.x() && t_s <= o.y()) return true;
  }
  return false;
}

void RangeBearingSensorConfig::validate(ConfigErrors& errors) const {
  for (std::size_t k = 0; k < outages.size(); ++k) {
    const Vec2& o = outages[k];
    require(errors, o.allFinite() && o.x() >= 0.0 && o.x() < o.y(),
            "outages[" + std::to_string(k) + "]", "must be [t0, t1] with 0 <= t0 < t1 (s)");
  }
  require(errors, std::isfinite(range) && range > 0.0, "range", "must be > 0 m");
  require(errors, std::isfinite(fov_deg) && fov_deg > 0.0 && fov_deg <= 360.0, "fov_deg",
          "must be in (0, 360] degrees");
  require(errors, std::isfinite(range_noise) && range_noise > 0.0, "range_noise",
          "must be > 0 m (the EKF needs a positive-definite measurement noise)");
  require(errors, std::isfinite(bearing_noise_deg) && bearing_noise_deg > 0.0, "bearing_noise_deg",
          "must be > 0 degrees (the EKF needs a positive-definite measurement noise)");
  require(errors, std::isfinite(rate) && rate > 0.0, "rate", "must be > 0 Hz");
}

void JcbbConfig::validate(ConfigErrors& errors) const {
  require(errors,
          std::isfinite(joint_confidence) && joint_confidence > 0.0 && joint_confidence < 1.0,
          "joint_confidence", "must be in (0, 1)");
  require(errors, confirmations >= 1, "confirmations", "must be >= 1");
  require(errors, window_scans >= confirmations, "window_scans", "must be >= confirmations");
  require(errors, max_tentative >= 0 && max_tentative <= 10000, "max_tentative",
          "must be in [0, 10000]");
  require(errors, max_nodes >= 1, "max_nodes", "must be >= 1");
  require(errors, std::isfinite(merge_chi2) && merge_chi2 >= 0.0, "merge_chi2",
          "must be >= 0 (0: no merging)");
  require(
      errors,
      std::isfinite(max_pose_inflation) && max_pose_inflation >= 1.0 && max_pose_inflation <= 1e6,
      "max_pose_inflation", "must be in [1, 1e6] (1: no inflation)");
}

void SlamConfig::validate(ConfigErrors& errors) const {
  require(errors, !to_string(association).empty(), "association",
          "must be " + enum_choices<DataAssociation>());
  const std::size_t first = errors.size();
  sensor.validate(errors);
  prefix_errors(errors, first, "sensor");
  const std::size_t first_jcbb = errors.size();
  jcbb.validate(errors);
  prefix_errors(errors, first_jcbb, "jcbb");
  require(errors, std::isfinite(odometry_noise) && odometry_noise >= 0.0 && odometry_noise < 1.0,
          "odometry_noise", "must be in [0, 1) (relative std of each wheel's speed)");
  require(errors, std::isfinite(odometry_noise_floor) && odometry_noise_floor >= 0.0,
          "odometry_noise_floor", "must be >= 0 m/s");
  require(errors, std::isfinite(odometry_correlation_s) && odometry_correlation_s >= 0.0,
          "odometry_correlation_s", "must be >= 0 s (0: white odometry noise)");
  require(errors, std::isfinite(gate_chi2) && gate_chi2 > 0.0, "gate_chi2", "must be > 0");
  require(errors, std::isfinite(new_landmark_chi2) && new_landmark_chi2 >= gate_chi2,
          "new_landmark_chi2", "must be >= gate_chi2");
  require(errors, std::isfinite(initial_position_std) && initial_position_std >= 0.0,
          "initial_position_std", "must be >= 0 m");
  require(errors, std::isfinite(initial_heading_std_deg) && initial_heading_std_deg >= 0.0,
          "initial_heading_std_deg", "must be >= 0 degrees");
  require(errors, max_landmarks >= 0 && max_landmarks <= 1000, "max_landmarks",
          "must be in [0, 1000] (the covariance is preallocated for all of them)");
}

}  // namespace fleetform::slam
