// Map management of EkfSlam's `jcbb` association: two map entries whose positions are jointly
// compatible are one landmark mapped twice, and are merged by a proper EKF update (docs/slam.md,
// "Map management").
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "fleetform/slam/ekf_slam.hpp"

namespace fleetform::slam {

double EkfSlam::entry_difference_d2(int a, int b) const {
  const int La = 3 + 2 * a, Lb = 3 + 2 * b;
  // delta = m_a - m_b, Cov(delta) = P_aa + P_bb - P_ab - P_ba with the cross-covariance.
  const Vec2 delta = mean_.segment<2>(La) - mean_.segment<2>(Lb);
  const Mat2 P_ab =
      La < Lb ? Mat2(cov_.block<2, 2>(La, Lb)) : Mat2(cov_.block<2, 2>(Lb, La).transpose());
  Mat2 S = landmark_covariance(a) + landmark_covariance(b) - P_ab - P_ab.transpose();
  S = 0.5 * (S + S.transpose());
  const Eigen::LLT<Mat2> llt(S);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  return delta.dot(llt.solve(delta));
}

void EkfSlam::merge_entries(int keep, int drop) {
  if (keep < 0 || drop < 0 || keep >= count_ || drop >= count_ || keep == drop) {
    throw std::invalid_argument("EkfSlam::merge_entries: need two distinct entries in [0, " +
                                std::to_string(count_) + "), got " + std::to_string(keep) +
                                " and " + std::to_string(drop));
  }
  const int n = state_size();
  const int Lk = 3 + 2 * keep, Ld = 3 + 2 * drop;
  // The constraint m_keep - m_drop = 0 as a noise-free measurement, H = [.. I .. -I ..]:
  // W = P H^T = P(:, keep) - P(:, drop) (n x 2, read from the stored upper triangle),
  // S = H W, K = W S^-1, x += K (0 - (m_keep - m_drop)), P -= W S^-1 W^T. Afterwards the two
  // entries are equal with equal rows of P, so dropping one is an exact marginalisation.
  auto W = work_w_.topRows(n);
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < 2; ++c) {
      const int ck = Lk + c, cd = Ld + c;
      const double pk = r <= ck ? cov_(r, ck) : cov_(ck, r);
      const double pd = r <= cd ? cov_(r, cd) : cov_(cd, r);
      W(r, c) = pk - pd;
    }
  }
  Mat2 S = W.middleRows<2>(Lk) - W.middleRows<2>(Ld);
  S = 0.5 * (S + S.transpose());
  const Eigen::LLT<Mat2> llt(S);
  if (llt.info() == Eigen::Success) {
    const Vec2 delta = mean_.segment<2>(Lk) - mean_.segment<2>(Ld);
    auto K = work_k_.topRows(n);
    K.noalias() = W * llt.solve(Mat2::Identity());
    mean_.head(n).noalias() -= K * delta;
    mean_(2) = wrap_angle(mean_(2));
    for (int j = 0; j < n; ++j) {
      const int len = j + 1;
      cov_.col(j).head(len) -= K.col(0).head(len) * W(j, 0) + K.col(1).head(len) * W(j, 1);
    }
  }
  // S singular: the two are already fully correlated (equal up to rounding); just drop.
  remove_entry(drop);
}

void EkfSlam::remove_entry(int index) {
  const int n = state_size();
  const int L = 3 + 2 * index;
  // Marginalisation: the rows and columns L, L+1 leave; later ones move up by two. Columns are
  // moved in ascending order, each read from two columns further on, so nothing is overwritten
  // before it is read (only the upper triangle is kept).
  for (int j = L; j + 2 < n; ++j) {
    cov_.col(j).head(L) = cov_.col(j + 2).head(L);
    cov_.col(j).segment(L, j - L + 1) = cov_.col(j + 2).segment(L + 2, j - L + 1);
  }
  for (int i = L; i + 2 < n; ++i) mean_(i) = mean_(i + 2);
  for (int k = index; k + 1 < count_; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    true_ids_[uk] = true_ids_[uk + 1];
    used_in_scan_[uk] = used_in_scan_[uk + 1];
  }
  --count_;
}

int EkfSlam::merge_compatible_entries() {
  const double gate = config_.jcbb.merge_chi2;
  if (!(gate > 0.0)) return 0;
  int merged = 0;
  // Only pairs with an entry touched by this scan can have become compatible (a fair
  // approximation: other updates move every entry together). Two entries both touched by this
  // scan were seen by different detections at once, so they are distinct landmarks.
  bool again = true;
  while (again) {
    again = false;
    for (int b = 0; b < count_ && !again; ++b) {
      if (used_in_scan_[static_cast<std::size_t>(b)] != scan_) continue;
      int best = -1;
      double best_d2 = gate;
      for (int a = 0; a < count_; ++a) {
        if (a == b || used_in_scan_[static_cast<std::size_t>(a)] == scan_) continue;
        const double d2 = entry_difference_d2(a, b);
        if (d2 <= best_d2) {
          best_d2 = d2;
          best = a;
        }
      }
      if (best < 0) continue;
      // The older entry (the smaller index) stays, keeping its evaluation id.
      const int keep = std::min(best, b), drop = std::max(best, b);
      used_in_scan_[static_cast<std::size_t>(keep)] = scan_;
      merge_entries(keep, drop);
      ++merged;
      again = true;  // indices moved: start over
    }
  }
  return merged;
}

}  // namespace fleetform::slam
