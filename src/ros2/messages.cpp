// Filling ROS 2 messages from the simulation's state (docs/ros2.md "Frames").
#include "fleetform/ros2/messages.hpp"

#include <cmath>
#include <cstdint>

namespace fleetform::ros2 {
namespace {

void set_header(double t_s, const std::string& frame, std_msgs_msg_dds__Header_& header) {
  header.stamp = to_time(t_s);
  header.frame_id = const_cast<char*>(frame.c_str());  // idlc's C strings are char*; not written
}

}  // namespace

builtin_interfaces_msg_dds__Time_ to_time(double t_s) {
  builtin_interfaces_msg_dds__Time_ time{};
  if (!(t_s >= 0.0) || !std::isfinite(t_s)) return time;
  const auto ns = static_cast<std::int64_t>(std::llround(t_s * 1e9));
  time.sec = static_cast<std::int32_t>(ns / 1000000000);
  time.nanosec = static_cast<std::uint32_t>(ns % 1000000000);
  return time;
}

void set_pose(double x_m, double y_m, double theta_rad, geometry_msgs_msg_dds__Pose_& pose) {
  pose.position.x = x_m;
  pose.position.y = y_m;
  pose.position.z = 0.0;
  // q = (0, 0, sin(theta/2), cos(theta/2)): a rotation of theta about z.
  pose.orientation.x = 0.0;
  pose.orientation.y = 0.0;
  pose.orientation.z = std::sin(0.5 * theta_rad);
  pose.orientation.w = std::cos(0.5 * theta_rad);
}

Vec3 relative_pose(const Vec3& a, const Vec3& b) {
  // R(-theta_a) (b_xy - a_xy), theta_b - theta_a wrapped to (-pi, pi].
  const double dx = b.x() - a.x();
  const double dy = b.y() - a.y();
  const double c = std::cos(a.z());
  const double s = std::sin(a.z());
  return Vec3(c * dx + s * dy, -s * dx + c * dy, std::remainder(b.z() - a.z(), 2.0 * kPi));
}

Vec3 compose_pose(const Vec3& a, const Vec3& b) {
  // a_xy + R(theta_a) b_xy, theta_a + theta_b wrapped to (-pi, pi].
  const double c = std::cos(a.z());
  const double s = std::sin(a.z());
  return Vec3(a.x() + c * b.x() - s * b.y(), a.y() + s * b.x() + c * b.y(),
              std::remainder(a.z() + b.z(), 2.0 * kPi));
}

double yaw_of(const geometry_msgs_msg_dds__Quaternion_& q) {
  if (q.x == 0.0 && q.y == 0.0 && q.z == 0.0 && q.w == 0.0) return std::nan("");
  // The z-y-x Euler yaw of q = (x, y, z, w): atan2(2 (w z + x y), 1 - 2 (y^2 + z^2)), written
  // homogeneous (w^2 + x^2 - y^2 - z^2 for the second argument) so that |q| does not matter.
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), q.w * q.w + q.x * q.x - q.y * q.y - q.z * q.z);
}

model::RobotState world_state(const Vec3& start, const nav_msgs_msg_dds__Odometry_& odom) {
  const geometry_msgs_msg_dds__Pose_& p = odom.pose.pose;
  const Vec3 pose = compose_pose(start, Vec3(p.position.x, p.position.y, yaw_of(p.orientation)));
  return model::RobotState{pose.x(), pose.y(), pose.z(), odom.twist.twist.linear.x,
                           odom.twist.twist.angular.z};
}

void fill_odometry(double t_s, const RobotFrames& frames, const Vec3& start,
                   const model::RobotState& state, nav_msgs_msg_dds__Odometry_& out) {
  set_header(t_s, frames.odom, out.header);
  out.child_frame_id = const_cast<char*>(frames.base_link.c_str());
  const Vec3 pose = relative_pose(start, Vec3(state.x, state.y, state.theta));
  set_pose(pose.x(), pose.y(), pose.z(), out.pose.pose);
  for (double& c : out.pose.covariance) c = 0.0;
  out.twist.twist.linear = {state.v, 0.0, 0.0};  // body frame: a unicycle moves along x only
  out.twist.twist.angular = {0.0, 0.0, state.omega};
  for (double& c : out.twist.covariance) c = 0.0;
}

void fill_transform(double t_s, const std::string& parent, const std::string& child,
                    const Vec3& pose, geometry_msgs_msg_dds__TransformStamped_& out) {
  set_header(t_s, parent, out.header);
  out.child_frame_id = const_cast<char*>(child.c_str());
  geometry_msgs_msg_dds__Pose_ p{};
  set_pose(pose.x(), pose.y(), pose.z(), p);
  out.transform.translation = {p.position.x, p.position.y, p.position.z};
  out.transform.rotation = p.orientation;
}

rosgraph_msgs_msg_dds__Clock_ to_clock(double t_s) {
  rosgraph_msgs_msg_dds__Clock_ clock{};
  clock.clock = to_time(t_s);
  return clock;
}

void fill_laser_scan(double t_s, const std::string& frame, const ScanView& scan,
                     sensor_msgs_msg_dds__LaserScan_& out) {
  set_header(t_s, frame, out.header);
  const auto beams = static_cast<std::uint32_t>(scan.ranges_m.size());
  out.angle_min = static_cast<float>(scan.angle_min_rad);
  out.angle_max = static_cast<float>(scan.angle_min_rad +
                                     scan.angle_increment_rad * (beams > 0 ? beams - 1 : 0));
  out.angle_increment = static_cast<float>(scan.angle_increment_rad);
  out.time_increment = 0.0F;  // every beam of a simulated scan is taken at once
  out.scan_time = static_cast<float>(scan.scan_time_s);
  out.range_min = 0.0F;
  out.range_max = static_cast<float>(scan.range_max_m);
  out.ranges._maximum = beams;
  out.ranges._length = beams;
  out.ranges._buffer = scan.ranges_m.data();
  out.ranges._release = false;
  out.intensities = {};
}

}  // namespace fleetform::ros2
