// The bridge seen from another process: a played listener (plain Cyclone, its own CDR decoding)
// receives /<robot>/odom as ROS 2's nav_msgs/Odometry with the simulated robot's pose in its odom
// frame; a played teleop drives a simulated robot through /<robot>/cmd_vel.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <sstream>
#include <thread>

#include "fleetform/fleetform.hpp"
#include "fleetform/ros2/bridge.hpp"
#include "ros2/dds_test_support.hpp"

namespace fs = fleetform::scenario;
namespace fsim = fleetform::sim;
namespace fr = fleetform::ros2;
namespace ft = fleetform::testing;

namespace {

/// Keeps the true state of robot 0 at every log tick, by tick time in ns.
class StateLog final : public fsim::Observer {
 public:
  void on_log(const fsim::Simulation& sim) override {
    const auto ns = static_cast<long long>(std::llround(sim.time_s() * 1e9));
    states[ns] = sim.robots()[0].state;
  }
  std::map<long long, fleetform::model::RobotState> states;
};

/// Steps `sim` (with a few ms of wall time per tick, so that DDS delivers in between) until
/// `done` or the simulated time limit.
void step_until(fsim::Simulation& sim, const std::atomic<bool>& done, double limit_s) {
  while (!done && sim.time_s() < limit_s && sim.step() == fsim::Status::running) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

}  // namespace

TEST(Ros2Bridge, OdometryDecodesAsRos2OnTheWire) {
  const int domain = ft::test_domain(1);
  fsim::Simulation sim(fs::parse_scenario("duration: 100\n"
                                          "robots:\n"
                                          "  - name: scout\n"
                                          "    start: [2, -1, 0.7]\n"
                                          "    path: {type: circle, center: [2, 2], radius: 3}\n",
                                          "scout.yaml"),
                       {.threads = 1});
  StateLog log;
  sim.add_observer(log);
  fr::BridgeOptions options;
  options.network.domain_id = domain;
  options.realtime_factor = 0.0;  // paced by step_until
  fr::Bridge bridge(options);
  bridge.attach(sim);

  std::vector<std::string> lines;
  std::atomic<bool> done{false};
  int status = -1;
  std::thread listener([&] {
    ft::Player player("listen " + std::to_string(domain) + " scout 5 20");
    status = player.finish(lines);
    done = true;
  });
  step_until(sim, done, 90.0);
  listener.join();
  ASSERT_EQ(status, 0) << "the listener got too few samples";

  int decoded = 0;
  for (const std::string& line : lines) {
    std::istringstream in(line);
    std::string kind;
    in >> kind;
    if (kind == "header") {
      EXPECT_EQ(line, "header 00 01 00 00");  // CDR_LE, as ROS 2's rmw writes it
      continue;
    }
    ASSERT_EQ(kind, "odom") << line;
    long long sec, nanosec;
    std::string frame, child;
    double p[7], t[6];
    in >> sec >> nanosec >> frame >> child;
    for (double& v : p) in >> v;
    for (double& v : t) in >> v;
    ASSERT_FALSE(in.fail()) << line;
    EXPECT_EQ(frame, "scout/odom");
    EXPECT_EQ(child, "scout/base_link");
    const long long ns = sec * 1000000000LL + nanosec;
    ASSERT_TRUE(log.states.count(ns)) << "no log tick at the stamp " << ns;
    const fleetform::model::RobotState& s = log.states[ns];
    // The pose in the odom frame (the start pose): R(-0.7) (p - (2, -1)), heading - 0.7.
    const double dx = s.x - 2.0, dy = s.y + 1.0;
    EXPECT_NEAR(p[0], std::cos(0.7) * dx + std::sin(0.7) * dy, 1e-12);
    EXPECT_NEAR(p[1], -std::sin(0.7) * dx + std::cos(0.7) * dy, 1e-12);
    EXPECT_EQ(p[2], 0.0);
    EXPECT_EQ(p[3], 0.0);
    EXPECT_EQ(p[4], 0.0);
    EXPECT_NEAR(2.0 * std::atan2(p[5], p[6]), std::remainder(s.theta - 0.7, 2.0 * fleetform::kPi),
                1e-9);
    EXPECT_EQ(t[0], s.v);
    EXPECT_EQ(t[5], s.omega);
    EXPECT_EQ(t[1] + t[2] + t[3] + t[4], 0.0);
    ++decoded;
  }
  EXPECT_EQ(decoded, 5);
}

TEST(Ros2Bridge, PlayedTeleopDrivesASimulatedRobot) {
  const int domain = ft::test_domain(2);
  fsim::Simulation sim(fs::parse_scenario("duration: 100\n"
                                          "robots:\n"
                                          "  - name: rover\n"
                                          "    start: [0, 0, 0]\n"
                                          "    control: {source: ros2, command_timeout: 0.5}\n",
                                          "rover.yaml"),
                       {.threads = 1});
  fr::BridgeOptions options;
  options.network.domain_id = domain;
  options.realtime_factor = 1.0;  // the teleop's 2 s of commands are 2 s of simulated time
  fr::Bridge bridge(options);
  bridge.attach(sim);
  std::atomic<bool> done{false};
  int status = -1;
  std::thread teleop([&] {
    std::vector<std::string> lines;
    ft::Player player("teleop " + std::to_string(domain) + " rover 0.4 0.0 2.5");
    status = player.finish(lines);
    done = true;
  });
  while (!done && sim.time_s() < 20.0) sim.step();
  teleop.join();
  ASSERT_EQ(status, 0);
  EXPECT_GT(bridge.commands_received(), 10u);
  // After about 2 s of commands the controller has settled on the commanded speed.
  EXPECT_NEAR(sim.robots()[0].state.v, 0.4, 0.03);
  EXPECT_NEAR(sim.robots()[0].state.omega, 0.0, 0.01);
  const double x_when_silent = sim.robots()[0].state.x;
  EXPECT_GT(x_when_silent, 0.3);
  EXPECT_NEAR(sim.robots()[0].state.y, 0.0, 0.01);  // straight ahead (omega = 0)
  // Silence: after the timeout the reference is (0, 0) and the robot stops.
  const double silent_at = sim.time_s();
  while (sim.time_s() < silent_at + 3.0) sim.step();
  EXPECT_NEAR(sim.robots()[0].state.v, 0.0, 0.02);
}

TEST(Ros2Bridge, PublishedScanReachesASensorDataReader) {
  // The scan path of the bridge (its caller, the simulation's lidar, comes later): a reader with
  // ROS 2's sensor-data QoS gets sensor_msgs/LaserScan on /<robot>/scan.
  const int domain = ft::test_domain(3);
  fsim::Simulation sim(fs::parse_scenario("robots:\n  - {name: scout, start: [0, 0, 0], "
                                          "path: {type: hold}}\n",
                                          "scout.yaml"),
                       {.threads = 1});
  fr::BridgeOptions options;
  options.network.domain_id = domain;
  options.realtime_factor = 0.0;
  fr::Bridge bridge(options);
  bridge.attach(sim);
  const dds_entity_t participant = dds_create_participant(domain, nullptr, nullptr);
  ASSERT_GT(participant, 0);
  const dds_entity_t topic = dds_create_topic(participant, &sensor_msgs_msg_dds__LaserScan__desc,
                                              "rt/scout/scan", nullptr, nullptr);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 5);
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, nullptr);
  dds_delete_qos(qos);
  ASSERT_GT(reader, 0);
  float ranges[4] = {1.0F, 2.0F, 3.0F, 4.0F};
  const fr::ScanView scan{-1.0, 0.5, 8.0, 0.1, ranges};
  void* samples[1] = {nullptr};
  dds_sample_info_t info;
  dds_return_t got = 0;
  for (int attempt = 0; attempt < 400 && got <= 0; ++attempt) {
    bridge.publish_scan(0, 0.25 * attempt, scan);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    got = dds_take(reader, samples, &info, 1, 1);
  }
  ASSERT_EQ(got, 1);
  const auto* msg = static_cast<const sensor_msgs_msg_dds__LaserScan_*>(samples[0]);
  EXPECT_STREQ(msg->header.frame_id, "scout/base_link");
  EXPECT_FLOAT_EQ(msg->angle_min, -1.0F);
  EXPECT_FLOAT_EQ(msg->angle_max, 0.5F);
  ASSERT_EQ(msg->ranges._length, 4u);
  EXPECT_FLOAT_EQ(msg->ranges._buffer[3], 4.0F);
  dds_return_loan(reader, samples, got);
  dds_delete(participant);
  EXPECT_THROW(bridge.publish_scan(5, 0.0, scan), std::out_of_range);
}

TEST(Ros2Bridge, TheSimulatedLidarsScansArePublishedAsLaserScan) {
  // A robot with a 6-beam lidar 1.5 m from a disc straight ahead: the bridge publishes each scan
  // of the lidar stage with the lidar's geometry and the simulation's own ranges.
  const int domain = ft::test_domain(6);
  fsim::Simulation sim(
      fs::parse_scenario("robots:\n  - {name: scout, start: [0, 0, 0], path: {type: hold},\n"
                         "     lidar: {beams: 6, fov_deg: 360, range: 5.0, range_noise: 0.0, "
                         "rate: 20}}\nworld:\n  obstacles:\n    - {center: [2.0, 0.0], radius: "
                         "0.5}\n",
                         "scout.yaml"),
      {.threads = 1});
  fr::BridgeOptions options;
  options.network.domain_id = domain;
  options.realtime_factor = 0.0;
  fr::Bridge bridge(options);
  bridge.attach(sim);
  const dds_entity_t participant = dds_create_participant(domain, nullptr, nullptr);
  ASSERT_GT(participant, 0);
  const dds_entity_t topic = dds_create_topic(participant, &sensor_msgs_msg_dds__LaserScan__desc,
                                              "rt/scout/scan", nullptr, nullptr);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 5);
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, nullptr);
  dds_delete_qos(qos);
  ASSERT_GT(reader, 0);
  void* samples[1] = {nullptr};
  dds_sample_info_t info;
  dds_return_t got = 0;
  // Discovery takes a moment: step (a scan every 5 control ticks) until a scan arrives.
  for (int attempt = 0; attempt < 2000 && got <= 0; ++attempt) {
    sim.step();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    got = dds_take(reader, samples, &info, 1, 1);
  }
  ASSERT_EQ(got, 1);
  const auto* msg = static_cast<const sensor_msgs_msg_dds__LaserScan_*>(samples[0]);
  EXPECT_STREQ(msg->header.frame_id, "scout/base_link");
  EXPECT_FLOAT_EQ(msg->angle_min, static_cast<float>(-fleetform::kPi));
  EXPECT_FLOAT_EQ(msg->angle_increment, static_cast<float>(fleetform::kPi / 3));
  EXPECT_FLOAT_EQ(msg->range_max, 5.0F);
  EXPECT_FLOAT_EQ(msg->scan_time, 0.05F);
  ASSERT_EQ(msg->ranges._length, 6u);
  // Beam 3 points along the heading: the disc's near side at 1.5 m; beam 0 backwards: no return.
  EXPECT_NEAR(msg->ranges._buffer[3], 1.5F, 1e-5);
  EXPECT_FLOAT_EQ(msg->ranges._buffer[0], 5.0F);
  // Stamped at a multiple of the scan period.
  const double stamp = msg->header.stamp.sec + 1e-9 * msg->header.stamp.nanosec;
  EXPECT_NEAR(std::remainder(stamp, 0.05), 0.0, 1e-6) << stamp;
  dds_return_loan(reader, samples, got);
  dds_delete(participant);
}
