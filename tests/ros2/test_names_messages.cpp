// ROS 2 names of robots and the pose arithmetic of the messages.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "fleetform/ros2/messages.hpp"
#include "fleetform/ros2/names.hpp"

namespace fr = fleetform::ros2;
using fleetform::Vec3;

TEST(Ros2Names, RobotNamesBecomeNameTokens) {
  EXPECT_EQ(fr::ros_namespace("leader"), "leader");
  EXPECT_EQ(fr::ros_namespace("follower1-2"), "follower1_2");
  EXPECT_EQ(fr::ros_namespace("2nd robot"), "_2nd_robot");
  EXPECT_THROW(fr::ros_namespace(""), std::invalid_argument);
  EXPECT_EQ(fr::dds_topic("/leader/odom"), "rt/leader/odom");
  EXPECT_EQ(fr::dds_topic("tf"), "rt/tf");
}

TEST(Ros2Messages, TimeIsSecondsAndNanoseconds) {
  EXPECT_EQ(fr::to_time(0.0).sec, 0);
  EXPECT_EQ(fr::to_time(1.999999999).nanosec, 999999999u);
  EXPECT_EQ(fr::to_time(0.05 * 3).nanosec, 150000000u);  // rounded, not truncated
  EXPECT_EQ(fr::to_time(-1.0).sec, 0);
}

TEST(Ros2Messages, RelativePoseComposesBackToTheWorldPose) {
  // start ⊕ (start ⊖ pose) = pose, on random-ish poses.
  for (int k = 0; k < 20; ++k) {
    const Vec3 start(0.3 * k - 2.0, 1.0 - 0.2 * k, 0.7 * k - 3.0);
    const Vec3 pose(-1.0 + 0.45 * k, 0.1 * k * k - 4.0, 2.9 - 0.5 * k);
    const Vec3 rel = fr::relative_pose(start, pose);
    const double c = std::cos(start.z()), s = std::sin(start.z());
    EXPECT_NEAR(start.x() + c * rel.x() - s * rel.y(), pose.x(), 1e-12);
    EXPECT_NEAR(start.y() + s * rel.x() + c * rel.y(), pose.y(), 1e-12);
    EXPECT_NEAR(std::remainder(start.z() + rel.z() - pose.z(), 2.0 * fleetform::kPi), 0.0, 1e-12);
    EXPECT_LE(std::abs(rel.z()), fleetform::kPi);
  }
}

TEST(Ros2Messages, PoseQuaternionIsARotationAboutZ) {
  geometry_msgs_msg_dds__Pose_ pose{};
  fr::set_pose(1.0, -2.0, 2.5, pose);
  EXPECT_DOUBLE_EQ(pose.position.z, 0.0);
  EXPECT_DOUBLE_EQ(pose.orientation.x, 0.0);
  EXPECT_DOUBLE_EQ(pose.orientation.y, 0.0);
  // yaw = atan2(2 w z, 1 - 2 z^2) recovers the heading.
  const double z = pose.orientation.z, w = pose.orientation.w;
  EXPECT_NEAR(std::atan2(2.0 * w * z, 1.0 - 2.0 * z * z), 2.5, 1e-12);
  EXPECT_NEAR(z * z + w * w, 1.0, 1e-15);
}

TEST(Ros2Messages, ComposePoseUndoesRelativePose) {
  for (int k = 0; k < 20; ++k) {
    const Vec3 start(0.3 * k - 2.0, 1.0 - 0.2 * k, 0.7 * k - 3.0);
    const Vec3 pose(-1.0 + 0.45 * k, 0.1 * k * k - 4.0,
                    std::remainder(2.9 - 0.5 * k, 6.283185307179586));
    const Vec3 back = fr::compose_pose(start, fr::relative_pose(start, pose));
    EXPECT_NEAR(back.x(), pose.x(), 1e-12);
    EXPECT_NEAR(back.y(), pose.y(), 1e-12);
    EXPECT_NEAR(std::remainder(back.z() - pose.z(), 2.0 * fleetform::kPi), 0.0, 1e-12);
  }
  // A quarter turn: (1, 0) seen from a frame at (2, 3) heading pi/2 is (2, 4) in the world.
  const Vec3 p = fr::compose_pose(Vec3(2.0, 3.0, fleetform::kPi / 2), Vec3(1.0, 0.0, 0.5));
  EXPECT_NEAR(p.x(), 2.0, 1e-12);
  EXPECT_NEAR(p.y(), 4.0, 1e-12);
  EXPECT_NEAR(p.z(), fleetform::kPi / 2 + 0.5, 1e-12);
}

TEST(Ros2Messages, YawOfAQuaternionIgnoresItsNormAndRollPitch) {
  for (double theta : {-3.1, -1.0, 0.0, 0.4, 2.0, 3.1}) {
    geometry_msgs_msg_dds__Pose_ pose{};
    fr::set_pose(0.0, 0.0, theta, pose);
    EXPECT_NEAR(fr::yaw_of(pose.orientation), theta, 1e-12);
    geometry_msgs_msg_dds__Quaternion_ scaled = pose.orientation;
    scaled.z *= 3.0;
    scaled.w *= 3.0;
    EXPECT_NEAR(fr::yaw_of(scaled), theta, 1e-12);
  }
  // Roll about x of a heading 0.7: q = q_z(0.7) q_x(0.3); the yaw stays 0.7 (z-y-x Euler).
  const double cz = std::cos(0.35), sz = std::sin(0.35), cx = std::cos(0.15), sx = std::sin(0.15);
  const geometry_msgs_msg_dds__Quaternion_ q{cz * sx, sz * sx, sz * cx, cz * cx};
  EXPECT_NEAR(fr::yaw_of(q), 0.7, 1e-12);
  EXPECT_TRUE(std::isnan(fr::yaw_of(geometry_msgs_msg_dds__Quaternion_{0, 0, 0, 0})));
}

TEST(Ros2Messages, WorldStateIsTheStartComposedWithTheOdometry) {
  nav_msgs_msg_dds__Odometry_ odom{};
  fr::set_pose(1.0, 0.0, 0.25, odom.pose.pose);
  odom.twist.twist.linear.x = 0.2;
  odom.twist.twist.angular.z = -0.1;
  // Its odom frame at (2, 3), heading pi/2: one metre ahead in odom is (2, 4) in the world.
  const fleetform::model::RobotState s = fr::world_state(Vec3(2.0, 3.0, fleetform::kPi / 2), odom);
  EXPECT_NEAR(s.x, 2.0, 1e-12);
  EXPECT_NEAR(s.y, 4.0, 1e-12);
  EXPECT_NEAR(s.theta, fleetform::kPi / 2 + 0.25, 1e-12);
  EXPECT_DOUBLE_EQ(s.v, 0.2);
  EXPECT_DOUBLE_EQ(s.omega, -0.1);
}
