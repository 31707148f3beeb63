#pragma once
// The EKF-SLAM models and their Jacobians (docs/design.md §5), as free functions so that each
// can be checked against finite differences. Jacobians are named J_out_in (manif style) and are
// written only when the pointer is non-null. Units: m, rad, s. Nothing here throws or allocates.
#include "fleetform/common/types.hpp"

namespace fleetform::slam {

using Mat23 = Eigen::Matrix<double, 2, 3>;
using Mat32 = Eigen::Matrix<double, 3, 2>;

/// Pose after moving with constant body velocities (v, omega) for dt: the exact unicycle arc,
/// written as its chord, x' = x + s cos(theta + omega dt/2), y' = y + s sin(theta + omega dt/2),
/// theta' = theta + omega dt with chord length s = v dt sinc(omega dt / 2) (exact for constant
/// v and omega, no singularity at omega = 0). theta' is not wrapped. v in m/s, omega in rad/s.
Vec3 motion_model(const Vec3& pose, double v, double omega, double dt_s,
                  Mat3* J_pose_pose = nullptr, Mat32* J_pose_vw = nullptr);

/// d(v, omega)/d(u_R, u_L) for wheel rim speeds u = (v +- R omega): [[1/2, 1/2], [1/2R, -1/2R]].
/// @pre half_track_m > 0.
Mat2 body_from_wheel_jacobian(double half_track_m);

/// Range (m) and bearing (rad, relative to the heading, wrapped to (-pi, pi]) of a landmark from a
/// pose. @pre the landmark is not at the pose's position when Jacobians are requested (they divide
/// by the range).
Vec2 range_bearing(const Vec3& pose, const Vec2& landmark, Mat23* J_z_pose = nullptr,
                   Mat2* J_z_landmark = nullptr);

/// Inverse measurement: the landmark at range z(0), bearing z(1) from the pose,
/// m = (x + r cos(theta + b), y + r sin(theta + b)), r in m, b in rad.
Vec2 landmark_from_range_bearing(const Vec3& pose, const Vec2& z, Mat23* J_m_pose = nullptr,
                                 Mat2* J_m_z = nullptr);

/// Normalised estimation error squared of the pose, e^T P^-1 e with e = truth - estimate and the
/// heading error wrapped to (-pi, pi]. Returns +inf when P is not positive definite.
double pose_nees(const Vec3& truth, const Vec3& estimate, const Mat3& covariance);

}  // namespace fleetform::slam
