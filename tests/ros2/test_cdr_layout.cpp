// The bytes Cyclone puts on the wire for ROS 2's types are ROS 2's: CDR little-endian with the
// 4-byte encapsulation header, every field where a hand-written encoding puts it.
#include <gtest/gtest.h>

#include <cmath>

#include "fleetform/ros2/messages.hpp"
#include "ros2/dds_test_support.hpp"

namespace ft = fleetform::testing;
namespace fr = fleetform::ros2;

TEST(CdrLayout, TwistIsSixDoublesAfterTheHeader) {
  geometry_msgs_msg_dds__Twist_ twist{};
  twist.linear = {1.5, -2.25, 0.125};
  twist.angular = {0.5, -0.75, 3.0};
  ft::CdrWriter expected;
  for (double v : {1.5, -2.25, 0.125, 0.5, -0.75, 3.0}) expected.put<double>(v);
  const std::vector<unsigned char> bytes =
      ft::cyclone_cdr(&geometry_msgs_msg_dds__Twist__desc, &twist, "rt/cdr_test/cmd_vel");
  ASSERT_EQ(bytes.size(), 4u + 48u);
  EXPECT_EQ(bytes, expected.bytes());
}

TEST(CdrLayout, OdometryOfTheBridgeFieldByField) {
  // A robot that started at (1, 2, pi/2) and is now at (1, 3, pi/2 + 0.3): in its odom frame it
  // is 1 m ahead (x) with a heading of 0.3 rad.
  fr::RobotFrames frames{"scout/odom", "scout/base_link"};
  fleetform::model::RobotState state{1.0, 3.0, 0.5 * fleetform::kPi + 0.3, 0.25, -0.125};
  nav_msgs_msg_dds__Odometry_ odom{};
  fr::fill_odometry(12.345678901, frames, fleetform::Vec3(1.0, 2.0, 0.5 * fleetform::kPi), state,
                    odom);

  ft::CdrWriter expected;
  expected.put<std::int32_t>(12);          // header.stamp.sec
  expected.put<std::uint32_t>(345678901);  // header.stamp.nanosec
  expected.put_string("scout/odom");       // header.frame_id
  expected.put_string("scout/base_link");  // child_frame_id
  const double position[3] = {1.0, 0.0, 0.0};
  const double orientation[4] = {0.0, 0.0, std::sin(0.15), std::cos(0.15)};
  std::vector<double> pose(position, position + 3);
  pose.insert(pose.end(), orientation, orientation + 4);
  std::vector<double> twist = {0.25, 0.0, 0.0, 0.0, 0.0, -0.125};

  const std::vector<unsigned char> bytes =
      ft::cyclone_cdr(&nav_msgs_msg_dds__Odometry__desc, &odom, "rt/cdr_test/odom");
  // The pose as encoded, compared with a tolerance (the rotation's round-off), then the bytes.
  ASSERT_EQ(bytes.size(), 4u + 8u + (4u + 11u) + 1u + (4u + 16u) + 4u + 8u * (7 + 36 + 6 + 36));
  std::size_t at = 4 + 8 + 15 + 1 + 20 + 4;  // the first double, 8-aligned in the payload
  for (std::size_t k = 0; k < 7; ++k) {
    double v;
    std::memcpy(&v, bytes.data() + at + 8 * k, 8);
    EXPECT_NEAR(v, pose[k], 1e-12) << "pose field " << k;
    pose[k] = v;  // the exact value, for the byte comparison
  }
  for (double v : pose) expected.put<double>(v);
  for (int k = 0; k < 36; ++k) expected.put<double>(0.0);  // pose.covariance
  for (double v : twist) expected.put<double>(v);
  for (int k = 0; k < 36; ++k) expected.put<double>(0.0);  // twist.covariance
  EXPECT_EQ(bytes, expected.bytes());
}

TEST(CdrLayout, ClockIsTwoIntegers) {
  const rosgraph_msgs_msg_dds__Clock_ clock = fr::to_clock(3.5);
  ft::CdrWriter expected;
  expected.put<std::int32_t>(3);
  expected.put<std::uint32_t>(500000000);
  EXPECT_EQ(ft::cyclone_cdr(&rosgraph_msgs_msg_dds__Clock__desc, &clock, "rt/cdr_test/clock"),
            expected.bytes());
}

TEST(CdrLayout, LaserScanOfTheBridge) {
  float ranges[3] = {1.0F, 2.5F, 8.0F};
  fr::ScanView scan{-0.5, 0.5, 8.0, 0.1, ranges};
  sensor_msgs_msg_dds__LaserScan_ msg{};
  const std::string frame = "scout/base_link";  // the message points into it
  fr::fill_laser_scan(2.0, frame, scan, msg);
  ft::CdrWriter expected;
  expected.put<std::int32_t>(2);
  expected.put<std::uint32_t>(0);
  expected.put_string("scout/base_link");
  for (float v : {-0.5F, 0.5F, 0.5F, 0.0F, 0.1F, 0.0F, 8.0F}) expected.put<float>(v);
  expected.put<std::uint32_t>(3);
  for (float v : ranges) expected.put<float>(v);
  expected.put<std::uint32_t>(0);  // no intensities
  EXPECT_EQ(ft::cyclone_cdr(&sensor_msgs_msg_dds__LaserScan__desc, &msg, "rt/cdr_test/scan"),
            expected.bytes());
}
