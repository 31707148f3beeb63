// Pose inflation of EkfSlam's `jcbb` association (docs/slam.md, "Pose inflation"): a scan whose
// detections the map cannot explain under the current pose covariance says that the process
// noise since the last fusion was underestimated (on real odometry it is, after long stretches
// without detections). The smallest scale of the pose covariance under which the scan becomes
// jointly compatible, unambiguously, is taken as the missing process noise -- an
// innovation-based adaptive rule in the spirit of Mehra's covariance matching, applied per scan.
#include <algorithm>
#include <limits>

#include "fleetform/slam/ekf_slam.hpp"

namespace fleetform::slam {

bool EkfSlam::inflate_to_explain(std::span<const LandmarkObservation> observations, int pairs) {
  const double max_scale = config_.jcbb.max_pose_inflation;
  const int m = static_cast<int>(observations.size());
  if (!(max_scale > 1.0) || count_ == 0) return false;
  // Only a detection that would start a new landmark (d^2 > new_landmark_chi2 to every entry) is
  // unexplained. One within new_landmark_chi2 of an entry is the gate's expected tail or an
  // ambiguity, which a larger covariance cannot resolve; a consistent filter is left alone.
  bool unexplained = false;
  for (int i = 0; i < m; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    if (assign_[ui] < 0 && observations[ui].range_m > kMinRange &&
        d2_min_[ui] > config_.new_landmark_chi2) {
      unexplained = true;
    }
  }
  if (!unexplained) return false;

  const Mat3 P0 = pose_covariance();
  const std::span<int> trial(trial_.data(), static_cast<std::size_t>(m));
  double scale = 1.0;
  while (scale < max_scale) {
    scale = std::min(2.0 * scale, max_scale);
    // P_rr <- scale P_rr, i.e. P += blockdiag((scale - 1) P_rr, 0): a positive semi-definite
    // addition (process noise), so P stays positive definite and P_rm is unchanged.
    cov_.topLeftCorner<3, 3>() = scale * P0;
    associate_jcbb(observations, trial);
    if (best_pairs_ <= pairs) continue;
    // Accepted only if it keeps every pair of the first search and each added pair is the
    // detection's only individually compatible entry: a larger covariance must explain the
    // scan, not choose between landmarks.
    bool accept = true;
    for (int i = 0; i < m && accept; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      if (assign_[ui] >= 0) {
        accept = trial[ui] == assign_[ui];
      } else if (trial[ui] >= 0) {
        accept = cand_begin_[ui + 1] - cand_begin_[ui] == 1;
      }
    }
    if (accept) {
      std::copy_n(trial.begin(), m, assign_.begin());
      return true;
    }
  }
  cov_.topLeftCorner<3, 3>() = P0;
  return false;
}

}  // namespace fleetform::slam
