#pragma once
// The leader's sensors (docs/design.md §1.1 and §5.5): wheel-encoder odometry and a range-bearing
// landmark sensor, plus a seeded landmark-field generator. All noise comes from fleetform::Rng.
#include <span>
#include <vector>

#include "fleetform/common/rng.hpp"
#include "fleetform/common/types.hpp"
#include "fleetform/slam/slam_config.hpp"

namespace fleetform::slam {

/// Body velocities as measured by the wheel encoders.
struct OdometryReading {
  double v = 0.0;      // m/s
  double omega = 0.0;  // rad/s
};

/// One landmark detection. `true_id` (index into the world's landmark list) is carried along for
/// `known` association and for evaluation; in `nearest` mode the filter never reads it except to
/// record, for evaluation only, which physical landmark created a map entry.
struct LandmarkObservation {
  double range_m = 0.0;
  double bearing_rad = 0.0;  // relative to the heading, in (-pi, pi]
  int true_id = -1;
};

/// Wheel-encoder odometry from the true body velocities. The wheel rim speeds u_R,L = v +- R omega
/// (= r times the wheel angular speeds (v +- R omega)/r; the wheel radius cancels for a relative
/// error) are each measured as u (1 + odometry_noise N(0,1)) + odometry_noise_floor N(0,1), and
/// mapped back to (v, omega). Independent draws on every call: the EKF's process noise assumes
/// exactly this per call of EkfSlam::predict (see EkfSlam::predict). Speeds in m/s and rad/s,
/// half_track_m = R (m). @pre half_track_m > 0. Never throws.
OdometryReading measure_odometry(double v_true, double omega_true, double half_track_m,
                                 const SlamConfig& config, Rng& rng);

/// Range-bearing scan from the true pose: every landmark with true range <= sensor.range and
/// |true bearing| <= fov_deg/2 yields one observation with range += range_noise N(0,1), bearing
/// += bearing_noise N(0,1) (wrapped). `out` is cleared and filled in landmark order; reserve
/// landmarks.size() in it beforehand and the call does not allocate. true_pose in m, m, rad;
/// landmarks in m. Throws only std::bad_alloc (when `out` must grow).
void sense_landmarks(const Vec3& true_pose, std::span<const Vec2> landmarks,
                     const RangeBearingSensorConfig& sensor, Rng& rng,
                     std::vector<LandmarkObservation>& out);

/// `count` landmarks uniform in the rectangle [lo, hi] with pairwise distance >= min_separation_m,
/// by rejection sampling (at most 1000 * count draws). Returns fewer than `count` when the
/// rectangle cannot hold them at that separation (the caller should report that). Lengths in m;
/// count <= 0 gives none. @pre lo <= hi componentwise. Throws only std::bad_alloc.
std::vector<Vec2> generate_landmarks(int count, const Vec2& lo, const Vec2& hi,
                                     double min_separation_m, Rng& rng);

}  // namespace fleetform::slam
