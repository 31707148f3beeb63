// Played ROS 2 nodes for the ROS 2 tests, written against the plain Cyclone DDS C API and ROS 2's
// message types (ros2/idl/), with none of the bridge's code, so that the tests check the bridge
// against an independent peer in another process. Every participant takes its configuration
// from CYCLONEDDS_URI (the tests set the loopback-only one).
//
//   player teleop DOMAIN NS V OMEGA SECONDS       publishes /NS/cmd_vel at 20 Hz, then exits
//   player listen DOMAIN NS COUNT TIMEOUT_S       prints COUNT samples of /NS/odom, decoded by
//                                                 hand from the CDR bytes Cyclone received
//   player robot DOMAIN NS SECONDS [STOP_AT_S [POSE_FILE]]
//                                                 a unicycle at 100 Hz: obeys /NS/cmd_vel
//                                                 (stops 0.5 s after the last one), publishes
//                                                 /NS/odom at 50 Hz (pose from its own origin)
//                                                 until STOP_AT_S (< 0: throughout), then
//                                                 falls silent; at the end prints its pose and
//                                                 the largest |v|, |omega| it was sent, and
//                                                 writes "x y theta" to POSE_FILE
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "geometry_msgs/msg/Twist.h"
#include "nav_msgs/msg/Odometry.h"

namespace {

using Clock = std::chrono::steady_clock;

int fail(const char* what, dds_return_t rc) {
  std::fprintf(stderr, "player: %s: %s\n", what, dds_strretcode(rc));
  return 1;
}

dds_qos_t* reliable_qos(int depth) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, depth);
  return qos;
}

/// Little-endian CDR (XCDR1) reader over a payload after its 4-byte encapsulation header:
/// primitives aligned to their size relative to the payload's start.
struct CdrReader {
  const unsigned char* data;
  std::size_t size;
  std::size_t pos = 0;
  bool ok = true;
  void align(std::size_t n) { pos = (pos + n - 1) / n * n; }
  template <class T>
  T get() {
    align(sizeof(T));
    T v{};
    if (pos + sizeof(T) > size) {
      ok = false;
      return v;
    }
    std::memcpy(&v, data + pos, sizeof(T));  // this machine is little-endian, as the data
    pos += sizeof(T);
    return v;
  }
  std::string str() {
    const auto n = get<std::uint32_t>();  // length with the terminating NUL
    if (n == 0 || pos + n > size) {
      ok = false;
      return {};
    }
    std::string s(reinterpret_cast<const char*>(data + pos), n - 1);
    pos += n;
    return s;
  }
};

int listen(dds_entity_t participant, const std::string& ns, int count, double timeout_s) {
  const std::string name = "rt/" + ns + "/odom";
  const dds_entity_t topic = dds_create_topic(participant, &nav_msgs_msg_dds__Odometry__desc,
                                              name.c_str(), nullptr, nullptr);
  if (topic < 0) return fail("topic", topic);
  dds_qos_t* qos = reliable_qos(100);
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, nullptr);
  dds_delete_qos(qos);
  if (reader < 0) return fail("reader", reader);
  const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
  int printed = 0;
  while (printed < count && Clock::now() < end) {
    struct ddsi_serdata* sample = nullptr;
    dds_sample_info_t info;
    const dds_return_t n = dds_takecdr(reader, &sample, 1, &info, DDS_ANY_STATE);
    if (n <= 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      continue;
    }
    const std::uint32_t size = ddsi_serdata_size(sample);
    std::vector<unsigned char> bytes(size);
    ddsi_serdata_to_ser(sample, 0, size, bytes.data());
    ddsi_serdata_unref(sample);
    if (!info.valid_data || size < 4) continue;
    // Encapsulation header: CDR_LE (0x00 0x01), options 0.
    std::printf("header %02x %02x %02x %02x\n", bytes[0], bytes[1], bytes[2], bytes[3]);
    CdrReader cdr{bytes.data() + 4, size - 4};
    const auto sec = cdr.get<std::int32_t>();
    const auto nanosec = cdr.get<std::uint32_t>();
    const std::string frame = cdr.str();
    const std::string child = cdr.str();
    double pose[7], pose_cov[36], twist[6], twist_cov[36];
    for (double& v : pose) v = cdr.get<double>();
    for (double& v : pose_cov) v = cdr.get<double>();
    for (double& v : twist) v = cdr.get<double>();
    for (double& v : twist_cov) v = cdr.get<double>();
    if (!cdr.ok || cdr.pos != cdr.size) {
      std::printf("bad %u bytes\n", size);
      continue;
    }
    std::printf("odom %d %u %s %s", sec, nanosec, frame.c_str(), child.c_str());
    for (double v : pose) std::printf(" %.17g", v);
    for (double v : twist) std::printf(" %.17g", v);
    std::printf("\n");
    std::fflush(stdout);
    ++printed;
  }
  return printed == count ? 0 : 3;
}

int teleop(dds_entity_t participant, const std::string& ns, double v, double omega,
           double seconds) {
  const std::string name = "rt/" + ns + "/cmd_vel";
  const dds_entity_t topic = dds_create_topic(participant, &geometry_msgs_msg_dds__Twist__desc,
                                              name.c_str(), nullptr, nullptr);
  if (topic < 0) return fail("topic", topic);
  dds_qos_t* qos = reliable_qos(10);  // as `ros2 topic pub` (reliable, keep last 10)
  const dds_entity_t writer = dds_create_writer(participant, topic, qos, nullptr);
  dds_delete_qos(qos);
  if (writer < 0) return fail("writer", writer);
  geometry_msgs_msg_dds__Twist_ twist{};
  twist.linear.x = v;
  twist.angular.z = omega;
  const auto start = Clock::now();
  const auto end = start + std::chrono::duration<double>(seconds);
  for (auto next = start; next < end; next += std::chrono::milliseconds(50)) {
    std::this_thread::sleep_until(next);
    const dds_return_t rc = dds_write(writer, &twist);
    if (rc < 0) return fail("write", rc);
  }
  return 0;
}

int robot(dds_entity_t participant, const std::string& ns, double seconds, double stop_at_s,
          const std::string& pose_file) {
  const std::string odom_name = "rt/" + ns + "/odom";
  const std::string cmd_name = "rt/" + ns + "/cmd_vel";
  const dds_entity_t odom_topic = dds_create_topic(participant, &nav_msgs_msg_dds__Odometry__desc,
                                                   odom_name.c_str(), nullptr, nullptr);
  const dds_entity_t cmd_topic = dds_create_topic(participant, &geometry_msgs_msg_dds__Twist__desc,
                                                  cmd_name.c_str(), nullptr, nullptr);
  if (odom_topic < 0 || cmd_topic < 0)
    return fail("topic", odom_topic < 0 ? odom_topic : cmd_topic);
  dds_qos_t* qos = reliable_qos(10);
  const dds_entity_t writer = dds_create_writer(participant, odom_topic, qos, nullptr);
  const dds_entity_t reader = dds_create_reader(participant, cmd_topic, qos, nullptr);
  dds_delete_qos(qos);
  if (writer < 0 || reader < 0) return fail("endpoint", writer < 0 ? writer : reader);
  const std::string frame = ns + "/odom";
  const std::string child = ns + "/base_link";
  double x = 0.0, y = 0.0, theta = 0.0, v = 0.0, omega = 0.0;
  double max_v = 0.0, max_omega = 0.0;  // the largest |v|, |omega| received
  const double dt = 0.01;
  auto last_command = Clock::now() - std::chrono::hours(1);
  const auto start = Clock::now();
  const auto end = start + std::chrono::duration<double>(seconds);
  int tick = 0;
  for (auto next = start; next < end; next += std::chrono::milliseconds(10), ++tick) {
    std::this_thread::sleep_until(next);
    geometry_msgs_msg_dds__Twist_ cmd{};
    void* samples[1] = {&cmd};
    dds_sample_info_t info;
    while (dds_take(reader, samples, &info, 1, 1) > 0) {
      if (!info.valid_data) continue;
      v = cmd.linear.x;
      omega = cmd.angular.z;
      max_v = std::max(max_v, std::fabs(v));
      max_omega = std::max(max_omega, std::fabs(omega));
      last_command = Clock::now();
    }
    if (Clock::now() - last_command > std::chrono::milliseconds(500)) v = omega = 0.0;
    // The unicycle, integrated exactly over dt for a constant (v, omega).
    if (std::fabs(omega) > 1e-9) {
      x += v / omega * (std::sin(theta + omega * dt) - std::sin(theta));
      y -= v / omega * (std::cos(theta + omega * dt) - std::cos(theta));
    } else {
      x += v * dt * std::cos(theta);
      y += v * dt * std::sin(theta);
    }
    theta = std::remainder(theta + omega * dt, 2.0 * M_PI);
    if (tick % 2 != 0) continue;
    const double t = std::chrono::duration<double>(Clock::now() - start).count();
    if (stop_at_s >= 0.0 && t >= stop_at_s) continue;  // silent from now on
    nav_msgs_msg_dds__Odometry_ odom{};
    odom.header.stamp.sec = static_cast<std::int32_t>(t);
    odom.header.stamp.nanosec = static_cast<std::uint32_t>((t - std::floor(t)) * 1e9);
    odom.header.frame_id = const_cast<char*>(frame.c_str());
    odom.child_frame_id = const_cast<char*>(child.c_str());
    odom.pose.pose.position.x = x;
    odom.pose.pose.position.y = y;
    odom.pose.pose.orientation.z = std::sin(0.5 * theta);
    odom.pose.pose.orientation.w = std::cos(0.5 * theta);
    odom.twist.twist.linear.x = v;
    odom.twist.twist.angular.z = omega;
    const dds_return_t rc = dds_write(writer, &odom);
    if (rc < 0) return fail("write", rc);
  }
  std::printf("robot %.17g %.17g %.17g\n", x, y, theta);
  std::printf("max_command %.17g %.17g\n", max_v, max_omega);
  if (!pose_file.empty()) {
    std::ofstream out(pose_file);
    out.precision(17);
    out << x << " " << y << " " << theta << "\n";
    if (!out) return fail("pose file", DDS_RETCODE_ERROR);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: player teleop|listen|robot DOMAIN NS ...\n");
    return 2;
  }
  const std::string mode = argv[1];
  const auto domain = static_cast<dds_domainid_t>(std::atoi(argv[2]));
  const std::string ns = argv[3];
  if (std::getenv("CYCLONEDDS_URI") == nullptr) {
    std::fprintf(stderr, "player: CYCLONEDDS_URI must name the loopback configuration\n");
    return 2;
  }
  const dds_entity_t participant = dds_create_participant(domain, nullptr, nullptr);
  if (participant < 0) return fail("participant", participant);
  int rc = 2;
  if (mode == "teleop" && argc == 7) {
    rc = teleop(participant, ns, std::atof(argv[4]), std::atof(argv[5]), std::atof(argv[6]));
  } else if (mode == "listen" && argc == 6) {
    rc = listen(participant, ns, std::atoi(argv[4]), std::atof(argv[5]));
  } else if (mode == "robot" && argc >= 5 && argc <= 7) {
    rc = robot(participant, ns, std::atof(argv[4]), argc >= 6 ? std::atof(argv[5]) : -1.0,
               argc >= 7 ? argv[6] : "");
  } else {
    std::fprintf(stderr, "player: bad arguments for %s\n", mode.c_str());
  }
  dds_delete(participant);
  return rc;
}
