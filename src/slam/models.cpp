#include "fleetform/slam/models.hpp"

#include <cmath>
#include <limits>

namespace fleetform::slam {
namespace {
// sinc(a) = sin(a)/a and its derivative, with Taylor series near 0 (|a| < 1e-4: the truncation
// error a^4/120 and a^3/30 is below double precision there).
double sinc(double a) {
  return std::abs(a) < 1e-4 ? 1.0 - a * a / 6.0 : std::sin(a) / a;
}
double sinc_derivative(double a) {
  return std::abs(a) < 1e-4 ? -a / 3.0 : (a * std::cos(a) - std::sin(a)) / (a * a);
}
}  // namespace

Vec3 motion_model(const Vec3& pose, double v, double omega, double dt_s, Mat3* J_pose_pose,
                  Mat32* J_pose_vw) {
  const double half_turn = 0.5 * omega * dt_s;
  const double heading = pose(2) + half_turn;  // chord direction of the arc
  const double c = std::cos(heading);
  const double s = std::sin(heading);
  const double sc = sinc(half_turn);
  const double chord = v * dt_s * sc;
  if (J_pose_pose != nullptr) {
    *J_pose_pose << 1.0, 0.0, -chord * s,  //
        0.0, 1.0, chord * c,               //
        0.0, 0.0, 1.0;
  }
  if (J_pose_vw != nullptr) {
    // d chord / d omega = v dt sinc'(omega dt/2) dt/2; d heading / d omega = dt/2.
    const double dchord_dw = v * dt_s * sinc_derivative(half_turn) * 0.5 * dt_s;
    *J_pose_vw << dt_s * sc * c, dchord_dw * c - chord * s * 0.5 * dt_s,  //
        dt_s * sc * s, dchord_dw * s + chord * c * 0.5 * dt_s,            //
        0.0, dt_s;
  }
  return {pose(0) + chord * c, pose(1) + chord * s, pose(2) + omega * dt_s};
}

Mat2 body_from_wheel_jacobian(double half_track_m) {
  Mat2 J;
  J << 0.5, 0.5, 0.5 / half_track_m, -0.5 / half_track_m;
  return J;
}

Vec2 range_bearing(const Vec3& pose, const Vec2& landmark, Mat23* J_z_pose, Mat2* J_z_landmark) {
  const double dx = landmark(0) - pose(0);
  const double dy = landmark(1) - pose(1);
  const double q = dx * dx + dy * dy;
  const double r = std::sqrt(q);
  if (J_z_pose != nullptr) {
    *J_z_pose << -dx / r, -dy / r, 0.0,  //
        dy / q, -dx / q, -1.0;
  }
  if (J_z_landmark != nullptr) {
    *J_z_landmark << dx / r, dy / r,  //
        -dy / q, dx / q;
  }
  return {r, wrap_angle(std::atan2(dy, dx) - pose(2))};
}

Vec2 landmark_from_range_bearing(const Vec3& pose, const Vec2& z, Mat23* J_m_pose, Mat2* J_m_z) {
  const double angle = pose(2) + z(1);
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  if (J_m_pose != nullptr) {
    *J_m_pose << 1.0, 0.0, -z(0) * s,  //
        0.0, 1.0, z(0) * c;
  }
  if (J_m_z != nullptr) {
    *J_m_z << c, -z(0) * s,  //
        s, z(0) * c;
  }
  return {pose(0) + z(0) * c, pose(1) + z(0) * s};
}

double pose_nees(const Vec3& truth, const Vec3& estimate, const Mat3& covariance) {
  Vec3 error = truth - estimate;
  error(2) = wrap_angle(error(2));
  const Eigen::LLT<Mat3> llt(covariance);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  return error.dot(llt.solve(error));
}

}  // namespace fleetform::slam
