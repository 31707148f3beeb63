// The `jcbb` association of EkfSlam: joint compatibility branch and bound over one scan (Neira &
// Tardos 2001) and the tentative stage that keeps unconfirmed detections out of the map
// (docs/slam.md).
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "fleetform/slam/chi2.hpp"
#include "fleetform/slam/ekf_slam.hpp"
#include "fleetform/slam/models.hpp"

namespace fleetform::slam {

void EkfSlam::ensure_scan_capacity(int observations) {
  if (observations <= jc_scan_size_) return;
  const int m = std::max(observations, 2 * jc_scan_size_);
  const auto um = static_cast<std::size_t>(m);
  cand_begin_.assign(um + 1, 0);
  cand_.resize(um * static_cast<std::size_t>(std::max(capacity_, 1)));
  d2_min_.assign(um, 0.0);
  jc_z_.assign(um, Vec2::Zero());
  path_entry_.assign(um, -1);
  path_obs_.assign(um, -1);
  best_.assign(um, -1);
  assign_.assign(um, -1);
  trial_.assign(um, -1);
  chi2_joint_.assign(um + 1, 0.0);
  for (int k = 1; k <= m; ++k) {
    chi2_joint_[static_cast<std::size_t>(k)] =
        chi2_quantile(config_.jcbb.joint_confidence, 2.0 * k);
  }
  jc_L_ = Eigen::MatrixXd::Zero(2 * m, 2 * m);
  jc_y_ = Eigen::VectorXd::Zero(2 * m);
  jc_X_.resize(2 * m, 2);
  jc_scan_size_ = m;
}

double EkfSlam::extend_joint(int obs, int entry, int pairs, double d2) {
  const int k2 = 2 * pairs;
  const int Lb = 3 + 2 * entry;
  const Mat23& Hr_b = jc_Hr_[static_cast<std::size_t>(entry)];
  const Mat2& Hm_b = jc_Hm_[static_cast<std::size_t>(entry)];
  const Mat32 P_rb = cov_.block<3, 2>(0, Lb);
  // Diagonal block of S_H: H_b P H_b^T + R over the robot and landmark columns.
  const Mat2 cross_b = Hr_b * P_rb * Hm_b.transpose();
  Mat2 C = Hr_b * jc_Prr_ * Hr_b.transpose() + cross_b + cross_b.transpose() +
           Hm_b * landmark_covariance(entry) * Hm_b.transpose() + meas_cov_;
  Vec2 nu = jc_z_[static_cast<std::size_t>(obs)] - jc_zhat_[static_cast<std::size_t>(entry)];
  nu(1) = wrap_angle(nu(1));
  if (pairs > 0) {
    // Off-diagonal blocks H_a P H_b^T (R is block diagonal), then X = L^-1 B and the Schur
    // complement C - X^T X of the new 2x2 block: S_H's Cholesky factor grows by two rows.
    auto X = jc_X_.topRows(k2);
    for (int a = 0; a < pairs; ++a) {
      const int ea = path_entry_[static_cast<std::size_t>(path_obs_[static_cast<std::size_t>(a)])];
      const int La = 3 + 2 * ea;
      const Mat23& Hr_a = jc_Hr_[static_cast<std::size_t>(ea)];
      const Mat2& Hm_a = jc_Hm_[static_cast<std::size_t>(ea)];
      const Mat32 P_ra = cov_.block<3, 2>(0, La);
      const Mat2 P_ab =
          La < Lb ? Mat2(cov_.block<2, 2>(La, Lb)) : Mat2(cov_.block<2, 2>(Lb, La).transpose());
      const Mat2 B = Hr_a * jc_Prr_ * Hr_b.transpose() + Hr_a * P_rb * Hm_b.transpose() +
                     Hm_a * P_ra.transpose() * Hr_b.transpose() + Hm_a * P_ab * Hm_b.transpose();
      X.middleRows<2>(2 * a) = B;
    }
    jc_L_.topLeftCorner(k2, k2).triangularView<Eigen::Lower>().solveInPlace(X);
    C -= X.transpose() * X;
    nu -= X.transpose() * jc_y_.head(k2);
  }
  C = 0.5 * (C + C.transpose());
  const Eigen::LLT<Mat2> llt(C);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  const Mat2 Lc = llt.matrixL();
  const Vec2 y = Lc.triangularView<Eigen::Lower>().solve(nu);
  if (pairs > 0) jc_L_.block(k2, 0, 2, k2) = jc_X_.topRows(k2).transpose();
  jc_L_.block<2, 2>(k2, k2) = Lc;
  jc_y_.segment<2>(k2) = y;
  return d2 + y.squaredNorm();
}

void EkfSlam::jcbb_search(int obs, int pairs, double d2) {
  ++nodes_;
  const int total = jc_m_;
  if (obs == total) {
    if (pairs > best_pairs_ || (pairs == best_pairs_ && d2 < best_d2_)) {
      best_pairs_ = pairs;
      best_d2_ = d2;
      std::copy_n(path_entry_.begin(), total, best_.begin());
    }
    return;
  }
  // Bound: the pairings reachable from here are pairs + (total - obs); the joint d^2 never
  // decreases along a path (a marginal's Mahalanobis distance is at most the joint's).
  const int reachable = pairs + (total - obs);
  if (reachable < best_pairs_ || (reachable == best_pairs_ && d2 >= best_d2_)) return;
  if (nodes_ > config_.jcbb.max_nodes) return;
  const auto uo = static_cast<std::size_t>(obs);
  for (int c = cand_begin_[uo]; c < cand_begin_[uo + 1]; ++c) {
    const int entry = cand_[static_cast<std::size_t>(c)].first;
    if (jc_used_[static_cast<std::size_t>(entry)]) continue;
    const double joint = extend_joint(obs, entry, pairs, d2);
    if (!(joint <= chi2_joint_[static_cast<std::size_t>(pairs + 1)])) continue;
    jc_used_[static_cast<std::size_t>(entry)] = 1;
    path_entry_[uo] = entry;
    path_obs_[static_cast<std::size_t>(pairs)] = obs;
    jcbb_search(obs + 1, pairs + 1, joint);
    path_entry_[uo] = -1;
    jc_used_[static_cast<std::size_t>(entry)] = 0;
  }
  jcbb_search(obs + 1, pairs, d2);  // observation `obs` unpaired
}

void EkfSlam::associate_jcbb(std::span<const LandmarkObservation> observations,
                             std::span<int> out) {
  if (out.size() != observations.size()) {
    throw std::invalid_argument(
        "EkfSlam::associate_jcbb: out.size() must equal observations.size()");
  }
  const int m = static_cast<int>(observations.size());
  if (jc_zhat_.size() < static_cast<std::size_t>(capacity_)) {
    // Not a jcbb filter: the per-entry workspace is allocated on first use.
    const auto cap = static_cast<std::size_t>(capacity_);
    jc_zhat_.resize(cap);
    jc_Hr_.resize(cap);
    jc_Hm_.resize(cap);
    jc_used_.assign(cap, 0);
  }
  ensure_scan_capacity(m);
  jc_m_ = m;
  jc_Prr_ = pose_covariance();
  for (int j = 0; j < count_; ++j) {
    const auto uj = static_cast<std::size_t>(j);
    jc_zhat_[uj] =
        range_bearing(mean_.head<3>(), mean_.segment<2>(3 + 2 * j), &jc_Hr_[uj], &jc_Hm_[uj]);
    jc_used_[uj] = 0;
  }
  // Individual compatibility: candidates of each observation, most likely first (so that good
  // hypotheses are found early and the bound prunes more).
  int c = 0;
  for (int i = 0; i < m; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const LandmarkObservation& obs = observations[ui];
    jc_z_[ui] = Vec2(obs.range_m, obs.bearing_rad);
    cand_begin_[ui] = c;
    d2_min_[ui] = std::numeric_limits<double>::infinity();
    path_entry_[ui] = -1;
    if (!(obs.range_m > kMinRange)) continue;
    for (int j = 0; j < count_; ++j) {
      const double d2 = mahalanobis(jc_z_[ui], j);
      d2_min_[ui] = std::min(d2_min_[ui], d2);
      if (d2 <= config_.gate_chi2) cand_[static_cast<std::size_t>(c++)] = {j, d2};
    }
    std::sort(cand_.begin() + cand_begin_[ui], cand_.begin() + c, [](const auto& a, const auto& b) {
      return a.second < b.second || (a.second == b.second && a.first < b.first);
    });
  }
  cand_begin_[static_cast<std::size_t>(m)] = c;
  best_pairs_ = 0;
  best_d2_ = 0.0;
  std::fill_n(best_.begin(), m, -1);
  nodes_ = 0;
  jcbb_search(0, 0, 0.0);
  std::copy_n(best_.begin(), m, out.begin());
}

void EkfSlam::handle_unpaired(const LandmarkObservation& obs, UpdateStats& stats) {
  const Vec2 z(obs.range_m, obs.bearing_rad);
  Mat23 G_p;
  Mat2 G_z;
  const Vec2 xy = landmark_from_range_bearing(mean_.head<3>(), z, &G_p, &G_z);
  const Mat2 cov = G_p * pose_covariance() * G_p.transpose() + G_z * meas_cov_ * G_z.transpose();
  // Nearest tentative landmark (not yet seen in this scan) by the d^2 of the two positions.
  int match = -1;
  double best = config_.gate_chi2;
  for (int t = 0; t < tentative_count_; ++t) {
    const Tentative& cand = tentative_[static_cast<std::size_t>(t)];
    if (cand.last_scan == scan_) continue;
    const Vec2 d = xy - cand.xy;
    const double d2 = d.dot((cov + cand.cov).ldlt().solve(d));
    if (d2 <= best) {
      best = d2;
      match = t;
    }
  }
  const int confirmations = config_.jcbb.confirmations;
  if (match < 0 && confirmations > 1) {
    if (tentative_count_ >= static_cast<int>(tentative_.size())) {
      ++stats.dropped;
      return;
    }
    tentative_[static_cast<std::size_t>(tentative_count_++)] = {xy, cov, 1, scan_, scan_};
    ++stats.tentative;
    return;
  }
  if (match >= 0) {
    Tentative& t = tentative_[static_cast<std::size_t>(match)];
    if (t.count + 1 < confirmations) {
      // Information-weighted mean of the sightings (for the gate of the next one).
      const Mat2 info_t = t.cov.inverse();
      const Mat2 info = cov.inverse();
      const Mat2 fused = (info_t + info).inverse();
      t.xy = fused * (info_t * t.xy + info * xy);
      t.cov = 0.5 * (fused + fused.transpose());
      ++t.count;
      t.last_scan = scan_;
      ++stats.tentative;
      return;
    }
    // Confirmed: leaves the tentative list and enters the map from this sighting.
    tentative_[static_cast<std::size_t>(match)] =
        tentative_[static_cast<std::size_t>(--tentative_count_)];
  }
  if (count_ >= capacity_) {
    ++stats.dropped;
    return;
  }
  add_landmark(z, obs.true_id);
  ++stats.created;
}

UpdateStats EkfSlam::update_jcbb(std::span<const LandmarkObservation> observations) {
  UpdateStats stats;
  ++scan_;
  // Tentative landmarks not confirmed within the window are dropped (order kept: determinism).
  int kept = 0;
  for (int t = 0; t < tentative_count_; ++t) {
    const Tentative& cand = tentative_[static_cast<std::size_t>(t)];
    if (scan_ - cand.first_scan < config_.jcbb.window_scans) {
      tentative_[static_cast<std::size_t>(kept++)] = cand;
    }
  }
  tentative_count_ = kept;
  const int m = static_cast<int>(observations.size());
  ensure_scan_capacity(m);
  associate_jcbb(observations, std::span<int>(assign_.data(), static_cast<std::size_t>(m)));
  stats.inflated = inflate_to_explain(observations, best_pairs_) ? 1 : 0;
  for (int i = 0; i < m; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const int entry = assign_[ui];
    if (!(observations[ui].range_m > kMinRange)) {
      ++stats.discarded;
    } else if (entry >= 0) {
      if ((mean_.segment<2>(3 + 2 * entry) - mean_.head<2>()).norm() < kMinRange) {
        ++stats.discarded;
        continue;
      }
      fuse(jc_z_[ui], entry);
      used_in_scan_[static_cast<std::size_t>(entry)] = scan_;
      ++stats.updated;
    }
  }
  // Unpaired detections after the pairs were fused (the pose is then at its best): near a map
  // entry -> ambiguous, discarded; far from all -> the tentative stage.
  for (int i = 0; i < m; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    if (assign_[ui] >= 0 || !(observations[ui].range_m > kMinRange)) continue;
    if (d2_min_[ui] <= config_.new_landmark_chi2) {
      ++stats.discarded;
    } else {
      handle_unpaired(observations[ui], stats);
    }
  }
  stats.merged = merge_compatible_entries();
  if (stats.updated > 0) t_unobserved_s_ = 0.0;
  return stats;
}

}  // namespace fleetform::slam
