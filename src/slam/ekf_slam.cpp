#include "fleetform/slam/ekf_slam.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "fleetform/slam/models.hpp"

namespace fleetform::slam {
namespace {
constexpr double kDegToRad = kPi / 180.0;
}  // namespace

EkfSlam::EkfSlam(const SlamConfig& config, double half_track_m, const Vec3& initial_pose)
    : config_(config),
      half_track_m_(half_track_m),
      nearest_(config.association == DataAssociation::nearest),
      capacity_(config.max_landmarks) {
  // Checked in every build type: an invalid capacity or noise would corrupt the preallocation or
  // make the filter singular.
  ConfigErrors errors;
  config.validate(errors);
  if (!errors.empty()) {
    throw std::invalid_argument("EkfSlam: config." + errors.front().key + ": " +
                                errors.front().message);
  }
  if (!(std::isfinite(half_track_m) && half_track_m > 0.0)) {
    throw std::invalid_argument("EkfSlam: half_track_m must be > 0, got " +
                                std::to_string(half_track_m));
  }
  const double bearing_std = config.sensor.bearing_noise_deg * kDegToRad;
  meas_cov_ << config.sensor.range_noise * config.sensor.range_noise, 0.0, 0.0,
      bearing_std * bearing_std;
  const int n_max = 3 + 2 * capacity_;
  mean_ = Eigen::VectorXd::Zero(n_max);
  cov_ = Eigen::MatrixXd::Zero(n_max, n_max);
  mean_.head<3>() = initial_pose;
  mean_(2) = wrap_angle(mean_(2));
  const double sp = config.initial_position_std;
  const double sh = config.initial_heading_std_deg * kDegToRad;
  cov_(0, 0) = sp * sp;
  cov_(1, 1) = sp * sp;
  cov_(2, 2) = sh * sh;
  true_ids_.assign(static_cast<std::size_t>(capacity_), -1);
  used_in_scan_.assign(static_cast<std::size_t>(capacity_), -1);
  work_w_.resize(n_max, 2);
  work_k_.resize(n_max, 2);
  work_c_.resize(n_max, 2);
  if (config.association == DataAssociation::jcbb) {
    const auto cap = static_cast<std::size_t>(capacity_);
    jc_zhat_.resize(cap);
    jc_Hr_.resize(cap);
    jc_Hm_.resize(cap);
    jc_used_.assign(cap, 0);
    tentative_.resize(static_cast<std::size_t>(config.jcbb.max_tentative));
    ensure_scan_capacity(16);
  }
}

Mat3 EkfSlam::pose_covariance() const {
  return cov_.topLeftCorner<3, 3>().selfadjointView<Eigen::Upper>();
}

Mat2 EkfSlam::landmark_covariance(int index) const {
  const int L = 3 + 2 * index;
  return cov_.block<2, 2>(L, L).selfadjointView<Eigen::Upper>();
}

Eigen::MatrixXd EkfSlam::covariance() const {
  const int n = state_size();
  return cov_.topLeftCorner(n, n).selfadjointView<Eigen::Upper>();
}

void EkfSlam::predict(const OdometryReading& odometry, double dt_s) {
  Mat3 F;     // J_pose_pose
  Mat32 Gvw;  // J_pose_(v,omega)
  const Vec3 next = motion_model(mean_.head<3>(), odometry.v, odometry.omega, dt_s, &F, &Gvw);
  mean_.head<3>() = next;
  mean_(2) = wrap_angle(mean_(2));

  // Wheel noise of this reading (the model of measure_odometry), evaluated at the measured rim
  // speeds, mapped to the pose: Q = G Sigma_u G^T with G = J_pose_vw * J_vw_u.
  const double u_right = odometry.v + half_track_m_ * odometry.omega;
  const double u_left = odometry.v - half_track_m_ * odometry.omega;
  const double rel = config_.odometry_noise;
  const double floor_sq = config_.odometry_noise_floor * config_.odometry_noise_floor;
  const Vec2 wheel_var(rel * rel * u_right * u_right + floor_sq,
                       rel * rel * u_left * u_left + floor_sq);
  const Mat32 G = Gvw * body_from_wheel_jacobian(half_track_m_);
  Mat3 Q = G * wheel_var.asDiagonal() * G.transpose();
  if (config_.odometry_correlation_s > 0.0) {
    // A time-correlated error: the variance increment of a constant unknown bias grows linearly
    // with the time it has gone unobserved (slam_config.hpp, odometry_correlation_s).
    Q *= 1.0 + t_unobserved_s_ / config_.odometry_correlation_s;
    t_unobserved_s_ += dt_s;
  }

  // P_rr <- F P_rr F^T + Q, P_rm <- F P_rm; P_mm untouched: O(n), never a full-matrix product.
  const Mat3 P_rr = pose_covariance();
  const Mat3 P_rr_next = F * P_rr * F.transpose() + Q;
  cov_.topLeftCorner<3, 3>() = 0.5 * (P_rr_next + P_rr_next.transpose());
  const int m = 2 * count_;
  if (m > 0) {
    // F = [[1, 0, a], [0, 1, b], [0, 0, 1]]: rows x and y of P_rm gain a and b times row theta.
    auto rows = cov_.block(0, 3, 3, m);
    rows.row(0) += F(0, 2) * rows.row(2);
    rows.row(1) += F(1, 2) * rows.row(2);
  }
}

double EkfSlam::mahalanobis(const Vec2& z, int index) const {
  const int L = 3 + 2 * index;
  Mat23 H_r;
  Mat2 H_m;
  const Vec2 z_hat = range_bearing(mean_.head<3>(), mean_.segment<2>(L), &H_r, &H_m);
  if (z_hat(0) < kMinRange) return std::numeric_limits<double>::infinity();
  // S = H P H^T + R over the 5 columns H touches.
  const Mat3 P_rr = pose_covariance();
  const Mat32 P_rl = cov_.block<3, 2>(0, L);
  const Mat2 P_ll = landmark_covariance(index);
  const Mat2 cross = H_r * P_rl * H_m.transpose();
  const Mat2 S = H_r * P_rr * H_r.transpose() + cross + cross.transpose() +
                 H_m * P_ll * H_m.transpose() + meas_cov_;
  Vec2 nu = z - z_hat;
  nu(1) = wrap_angle(nu(1));
  return nu.dot(S.ldlt().solve(nu));
}

void EkfSlam::fuse(const Vec2& z, int index) {
  const int n = state_size();
  const int L = 3 + 2 * index;
  const int tail = n - L - 2;
  Mat23 H_r;
  Mat2 H_m;
  const Vec2 z_hat = range_bearing(mean_.head<3>(), mean_.segment<2>(L), &H_r, &H_m);

  // W = P H^T (n x 2) from the 5 columns H touches, O(n). Only the upper triangle of P is
  // stored, so column c of P is cov_(0:c, c) above the diagonal and row c, cov_(c, c:n), below.
  auto W = work_w_.topRows(n);
  W.topRows<3>().noalias() = pose_covariance() * H_r.transpose();
  W.bottomRows(n - 3).noalias() = cov_.block(0, 3, 3, n - 3).transpose() * H_r.transpose();
  W.topRows(L).noalias() += cov_.block(0, L, L, 2) * H_m.transpose();
  W.middleRows<2>(L).noalias() += landmark_covariance(index) * H_m.transpose();
  W.bottomRows(tail).noalias() += cov_.block(L, L + 2, 2, tail).transpose() * H_m.transpose();
  Mat2 S = H_r * W.topRows<3>() + H_m * W.middleRows<2>(L) + meas_cov_;
  S = 0.5 * (S + S.transpose());
  const Mat2 S_inv = S.inverse();

  auto K = work_k_.topRows(n);
  K.noalias() = W * S_inv;
  Vec2 nu = z - z_hat;
  nu(1) = wrap_angle(nu(1));  // bearing innovation wrapped
  if (innovations_ != nullptr) innovations_->push_back({index, nu, S});
  mean_.head(n).noalias() += K * nu;
  mean_(2) = wrap_angle(mean_(2));

  // Joseph form (I - KH) P (I - KH)^T + K R K^T expanded with HP = W^T:
  //   P - K W^T - W K^T + K S K^T = P - (K C^T + C K^T),  C = W - K S / 2,
  // a symmetric rank-4 correction applied to the stored upper triangle only: 2 n^2
  // multiply-adds per observation, no n x n temporary; symmetric by construction.
  auto C = work_c_.topRows(n);
  C.noalias() = W;
  C.noalias() -= 0.5 * (K * S);
  for (int j = 0; j < n; ++j) {
    const int len = j + 1;
    cov_.col(j).head(len) -= (K.col(0).head(len) * C(j, 0) + K.col(1).head(len) * C(j, 1)) +
                             (C.col(0).head(len) * K(j, 0) + C.col(1).head(len) * K(j, 1));
  }
}

void EkfSlam::add_landmark(const Vec2& z, int true_id) {
  const int n = state_size();
  const int L = n;
  Mat23 G_p;
  Mat2 G_z;
  mean_.segment<2>(L) = landmark_from_range_bearing(mean_.head<3>(), z, &G_p, &G_z);
  // P_Lx = G_p P_rx for every existing column (robot and map), stored as the new columns' upper
  // part P_xL = P_xr G_p^T; P_LL = G_p P_rr G_p^T + G_z R G_z^T.
  const Mat3 P_rr = pose_covariance();
  cov_.block(0, L, 3, 2).noalias() = P_rr * G_p.transpose();
  cov_.block(3, L, n - 3, 2).noalias() = cov_.block(0, 3, 3, n - 3).transpose() * G_p.transpose();
  const Mat2 P_ll = G_p * P_rr * G_p.transpose() + G_z * meas_cov_ * G_z.transpose();
  cov_.block<2, 2>(L, L) = 0.5 * (P_ll + P_ll.transpose());
  true_ids_[static_cast<std::size_t>(count_)] = true_id;
  used_in_scan_[static_cast<std::size_t>(count_)] = scan_;
  ++count_;
}

UpdateStats EkfSlam::update(std::span<const LandmarkObservation> observations) {
  if (config_.association == DataAssociation::jcbb) return update_jcbb(observations);
  UpdateStats stats;
  ++scan_;
  for (const LandmarkObservation& obs : observations) {
    const Vec2 z(obs.range_m, obs.bearing_rad);
    if (!(obs.range_m > kMinRange)) {
      ++stats.discarded;
      continue;
    }
    int match = -1;
    bool create = false;
    if (!nearest_) {
      for (int i = 0; i < count_; ++i) {
        if (true_ids_[static_cast<std::size_t>(i)] == obs.true_id) {
          match = i;
          break;
        }
      }
      create = match < 0;
    } else {
      double best = std::numeric_limits<double>::infinity();
      for (int i = 0; i < count_; ++i) {
        if (used_in_scan_[static_cast<std::size_t>(i)] == scan_) continue;
        const double d2 = mahalanobis(z, i);
        if (d2 < best) {
          best = d2;
          match = i;
        }
      }
      if (best > config_.gate_chi2) {
        create = best > config_.new_landmark_chi2;
        match = -1;
      }
    }
    if (match >= 0) {
      if ((mean_.segment<2>(3 + 2 * match) - mean_.head<2>()).norm() < kMinRange) {
        ++stats.discarded;
        continue;
      }
      fuse(z, match);
      used_in_scan_[static_cast<std::size_t>(match)] = scan_;
      ++stats.updated;
    } else if (create) {
      if (count_ >= capacity_) {
        ++stats.dropped;
      } else {
        add_landmark(z, obs.true_id);
        ++stats.created;
      }
    } else {
      ++stats.discarded;
    }
  }
  if (stats.updated > 0) t_unobserved_s_ = 0.0;
  return stats;
}

}  // namespace fleetform::slam
