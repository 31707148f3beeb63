#pragma once
// The ROS 2 messages the bridge publishes, filled from a simulation's state (docs/ros2.md
// "Topics", "Frames"). The types are the C structs Cyclone's idlc makes of ros2/idl/ (ROS 2's DDS
// mapping: nav_msgs::msg::dds_::Odometry_ is nav_msgs_msg_dds__Odometry_). Strings and sequences
// in the messages point into storage the caller owns; nothing here allocates.
#include <span>
#include <string>

#include "builtin_interfaces/msg/Time.h"
#include "fleetform/common/types.hpp"
#include "fleetform/model/plant.hpp"
#include "geometry_msgs/msg/TransformStamped.h"
#include "geometry_msgs/msg/Twist.h"
#include "nav_msgs/msg/Odometry.h"
#include "rosgraph_msgs/msg/Clock.h"
#include "sensor_msgs/msg/LaserScan.h"
#include "tf2_msgs/msg/TFMessage.h"

namespace fleetform::ros2 {

/// Simulated time as ROS time: whole seconds and nanoseconds (rounded to the nearest ns).
/// @pre t_s >= 0 and finite (the simulation's clock); anything else gives zero.
builtin_interfaces_msg_dds__Time_ to_time(double t_s);

/// A planar pose (x, y in m, theta in rad) as ROS's 3-D pose: z = 0, the quaternion of a rotation
/// theta about z.
void set_pose(double x_m, double y_m, double theta_rad, geometry_msgs_msg_dds__Pose_& pose);

/// b ⊖ a: the pose b seen from the frame of pose a (both (x, y, theta) in the same frame).
Vec3 relative_pose(const Vec3& a, const Vec3& b);

/// a ⊕ b: the pose b, given in the frame of pose a, in the frame a is given in (the inverse of
/// relative_pose: compose_pose(a, relative_pose(a, b)) = b, theta wrapped to (-pi, pi]).
Vec3 compose_pose(const Vec3& a, const Vec3& b);

/// The yaw (rad, (-pi, pi]) of a ROS quaternion: its rotation about z (roll and pitch ignored;
/// the quaternion need not be normalised). NaN for the zero quaternion.
double yaw_of(const geometry_msgs_msg_dds__Quaternion_& q);

/// A real robot's state in the world from its nav_msgs/Odometry (docs/ros2.md "Real robots"):
/// the pose of base_link in the robot's odom frame, placed at `start` (world = start ⊕ odom), and
/// v = twist.linear.x, omega = twist.angular.z (base_link). Non-finite fields give a non-finite
/// state (the caller skips it).
model::RobotState world_state(const Vec3& start, const nav_msgs_msg_dds__Odometry_& odom);

/// The frame names of one robot (storage for the messages' strings).
struct RobotFrames {
  std::string odom;       // `<ns>/odom`: the robot's odometry frame, its start pose in the world
  std::string base_link;  // `<ns>/base_link`: the robot's body (axle centre, x forward)
};

/// nav_msgs/Odometry of a robot: pose of base_link in its odom frame (start^-1 ⊕ pose), twist
/// (v, omega) in base_link. Covariances are zero: a simulated robot's odometry is its truth.
/// The message's strings point into `frames`.
void fill_odometry(double t_s, const RobotFrames& frames, const Vec3& start,
                   const model::RobotState& state, nav_msgs_msg_dds__Odometry_& out);
void fill_odometry(double, RobotFrames&&, const Vec3&, const model::RobotState&,
                   nav_msgs_msg_dds__Odometry_&) = delete;  // would dangle

/// One transform of /tf: `child` in `parent` at pose (x, y, theta). Strings point into the
/// arguments.
void fill_transform(double t_s, const std::string& parent, const std::string& child,
                    const Vec3& pose, geometry_msgs_msg_dds__TransformStamped_& out);
// The message would point into a temporary: refused at compile time.
void fill_transform(double, std::string&&, const std::string&, const Vec3&,
                    geometry_msgs_msg_dds__TransformStamped_&) = delete;
void fill_transform(double, const std::string&, std::string&&, const Vec3&,
                    geometry_msgs_msg_dds__TransformStamped_&) = delete;
void fill_transform(double, std::string&&, std::string&&, const Vec3&,
                    geometry_msgs_msg_dds__TransformStamped_&) = delete;

/// rosgraph_msgs/Clock at simulated time t_s.
rosgraph_msgs_msg_dds__Clock_ to_clock(double t_s);

/// A lidar scan as the bridge publishes it on /<robot>/scan.
struct ScanView {
  double angle_min_rad = 0.0;        // beam 0, relative to the heading
  double angle_increment_rad = 0.0;  // counter-clockwise
  double range_max_m = 0.0;          // a beam that hits nothing reads this
  double scan_time_s = 0.0;          // 1 / rate
  std::span<float> ranges_m;         // one per beam
};

/// sensor_msgs/LaserScan of a scan in frame `frame` (the robot's base_link: the lidar sits at the
/// axle centre). range_min is 0; no intensities. The ranges sequence points into scan.ranges_m.
void fill_laser_scan(double t_s, const std::string& frame, const ScanView& scan,
                     sensor_msgs_msg_dds__LaserScan_& out);
void fill_laser_scan(double, std::string&&, const ScanView&,
                     sensor_msgs_msg_dds__LaserScan_&) = delete;  // would dangle

}  // namespace fleetform::ros2
