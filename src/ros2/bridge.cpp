// The ROS 2 bridge: DDS writers and readers per robot, filled at the simulation's ticks
// (docs/ros2.md).
#include "fleetform/ros2/bridge.hpp"

#include <chrono>
#include <cmath>
#include <iostream>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "fleetform/ros2/names.hpp"
#include "fleetform/ros2/qos.hpp"
#include "fleetform/sim/model.hpp"
#include "fleetform/world/lidar.hpp"

namespace fleetform::ros2 {
namespace {

constexpr const char* kWorldFrame = "world";
constexpr int kTfDepth = 100;      // as tf2's broadcaster
constexpr int kCommandBatch = 16;  // cmd_vel samples taken per robot per tick (the last one wins)
constexpr int kOdomBatch = 16;     // a real robot's odom samples taken per tick (the newest wins)

// Topics, readers and writers belong to the participant: deleting it deletes them.
dds_entity_t make_topic(dds_entity_t participant, const dds_topic_descriptor_t* type,
                        const std::string& ros_topic) {
  const dds_entity_t t =
      dds_create_topic(participant, type, dds_topic(ros_topic).c_str(), nullptr, nullptr);
  check_dds(t, "cannot create DDS topic " + dds_topic(ros_topic));
  return t;
}

dds_entity_t make_writer(dds_entity_t participant, dds_entity_t topic, const Qos& qos,
                         const std::string& what) {
  const dds_entity_t w = dds_create_writer(participant, topic, qos.get(), nullptr);
  check_dds(w, "cannot create the DDS writer of " + what);
  return w;
}

/// Checks a write or take of the per-tick path; the message is built only on failure.
void check_io(dds_return_t rc, const char* what, const std::string& robot = {}) {
  if (rc < 0) check_dds(rc, std::string(what) + (robot.empty() ? "" : " of ") + robot);
}

}  // namespace

void BridgeOptions::validate() const {
  if (!std::isfinite(realtime_factor) || realtime_factor < 0.0) {
    throw std::invalid_argument("realtime factor " + std::to_string(realtime_factor) +
                                ": must be finite and >= 0 (0: as fast as possible)");
  }
  if (network.domain_id < 0 || network.domain_id > 232) {
    throw std::invalid_argument("ROS 2 domain id " + std::to_string(network.domain_id) +
                                ": must be 0 ... 232");
  }
}

/// The topics of one robot and the storage its messages point into.
struct RobotLink {
  std::size_t index = 0;
  RobotFrames frames;
  std::string ros_name;
  Vec3 start = Vec3::Zero();
  dds_entity_t odom_writer = 0;
  dds_entity_t scan_writer = 0;  // made at the first scan
  dds_entity_t cmd_reader = 0;   // `control.source: ros2` only
  // A real robot (`hardware: ros2`): its odom is read, its cmd_vel written (docs/ros2.md "Real
  // robots"); fleetform publishes neither its odom nor its odom -> base_link.
  dds_entity_t hw_odom_reader = 0;
  dds_entity_t hw_cmd_writer = 0;
  bool lost_reported = false;
  sim::RobotId id;
  // With a lidar: its schedule (a scan every lidar_ticks control ticks from t = 0), its geometry
  // and a float buffer for the message, sized once.
  long long lidar_ticks = 0;  // 0: no lidar
  ScanView scan_view;
  std::vector<float> scan_ranges;
};

struct Bridge::Impl {
  BridgeOptions options;
  sim::Simulation* simulation = nullptr;
  Entity participant;
  dds_entity_t tf_writer = 0, clock_writer = 0;
  std::vector<RobotLink> links;
  std::vector<geometry_msgs_msg_dds__TransformStamped_> transforms;  // 2 per robot, reused
  std::string world_frame = kWorldFrame;
  std::chrono::steady_clock::time_point wall_start;
  std::uint64_t commands = 0;
  geometry_msgs_msg_dds__Twist_ command_buffer[kCommandBatch] = {};
  void* command_samples[kCommandBatch] = {};
  dds_sample_info_t command_infos[kCommandBatch] = {};

  void make_links(const sim::Simulation& sim);
  void publish_clock(double t_s) const;
  void take_commands(double t_s);
  void pace(double t_s) const;
  void send_hardware_commands(const sim::Simulation& sim, bool stop) const;
  void take_odometry(double t_s);
  void report_losses(const sim::Simulation& sim);
};

void Bridge::Impl::make_links(const sim::Simulation& sim) {
  const dds_entity_t p = participant.get();
  tf_writer = make_writer(p, make_topic(p, &tf2_msgs_msg_dds__TFMessage__desc, "/tf"),
                          default_qos(kTfDepth), "/tf");
  clock_writer = make_writer(p, make_topic(p, &rosgraph_msgs_msg_dds__Clock__desc, "/clock"),
                             default_qos(), "/clock");
  std::set<std::string> taken;
  const sim::Model& model = *sim.model();
  for (std::size_t i = 0; i < model.robots.size(); ++i) {
    const sim::RobotModel& robot = model.robots[i];
    if (!robot.has_body()) continue;
    RobotLink link;
    link.index = i;
    link.id = sim::RobotId(i);
    link.ros_name = ros_namespace(robot.name);
    if (!taken.insert(link.ros_name).second) {
      throw std::invalid_argument("robot '" + robot.name + "': its ROS 2 namespace /" +
                                  link.ros_name + " is another robot's too (rename one)");
    }
    link.frames.odom = link.ros_name + "/odom";
    link.frames.base_link = link.ros_name + "/base_link";
    link.start = Vec3(robot.start.x, robot.start.y, robot.start.theta);
    const std::string odom = "/" + link.ros_name + "/odom";
    const dds_entity_t odom_topic = make_topic(p, &nav_msgs_msg_dds__Odometry__desc, odom);
    if (robot.is_hardware()) {
      // Best effort reads reliable and best-effort odometry alike (robot drivers publish either).
      link.hw_odom_reader = dds_create_reader(p, odom_topic, any_writer_qos().get(), nullptr);
      check_dds(link.hw_odom_reader, "cannot create the DDS reader of " + odom);
      const std::string cmd = "/" + link.ros_name + "/cmd_vel";
      // Reliable, keep last 10: rclcpp's default, which a robot base's cmd_vel subscriber has.
      link.hw_cmd_writer = make_writer(p, make_topic(p, &geometry_msgs_msg_dds__Twist__desc, cmd),
                                       default_qos(), cmd);
    } else {
      link.odom_writer = make_writer(p, odom_topic, default_qos(), odom);
    }
    if (robot.source == scenario::ReferenceSource::ros2) {
      const std::string cmd = "/" + link.ros_name + "/cmd_vel";
      link.cmd_reader =
          dds_create_reader(p, make_topic(p, &geometry_msgs_msg_dds__Twist__desc, cmd),
                            any_writer_qos().get(), nullptr);
      check_dds(link.cmd_reader, "cannot create the DDS reader of " + cmd);
    }
    const sim::RobotModel& model = sim.model()->robots[i];
    if (model.lidar) {
      const world::LidarConfig& lidar = *model.lidar;
      link.lidar_ticks = model.lidar_ticks;
      link.scan_ranges.assign(static_cast<std::size_t>(lidar.beams), 0.0F);
      link.scan_view.angle_min_rad = world::beam_angle_rad(lidar, 0);
      link.scan_view.angle_increment_rad = lidar.fov_deg * kPi / 180.0 / lidar.beams;
      link.scan_view.range_max_m = lidar.range_m;
      link.scan_view.scan_time_s = 1.0 / lidar.rate_hz;
    }
    links.push_back(std::move(link));
  }
  for (RobotLink& link : links) link.scan_view.ranges_m = link.scan_ranges;  // after the moves
  transforms.assign(2 * links.size(), geometry_msgs_msg_dds__TransformStamped_{});
  for (int k = 0; k < kCommandBatch; ++k) command_samples[k] = &command_buffer[k];
}

void Bridge::Impl::publish_clock(double t_s) const {
  const rosgraph_msgs_msg_dds__Clock_ clock = to_clock(t_s);
  check_io(dds_write(clock_writer, &clock), "cannot publish /clock");
}

void Bridge::Impl::take_commands(double t_s) {
  for (const RobotLink& link : links) {
    if (link.cmd_reader <= 0) continue;
    const dds_return_t n =
        dds_take(link.cmd_reader, command_samples, command_infos, kCommandBatch, kCommandBatch);
    check_io(n, "cannot take cmd_vel", link.ros_name);
    for (dds_return_t k = n - 1; k >= 0; --k) {  // the newest valid sample
      if (!command_infos[k].valid_data) continue;
      const geometry_msgs_msg_dds__Twist_& twist = command_buffer[k];
      const Vec2 velocity(twist.linear.x, twist.angular.z);
      if (!std::isfinite(velocity.x()) || !std::isfinite(velocity.y())) continue;  // ignored
      simulation->set_velocity_command(link.id, velocity, t_s);
      ++commands;
      break;
    }
  }
}

void Bridge::Impl::send_hardware_commands(const sim::Simulation& sim, bool stop) const {
  for (const RobotLink& link : links) {
    if (link.hw_cmd_writer <= 0) continue;
    const Vec2 command = stop ? Vec2::Zero() : sim.hardware_command(link.id);
    geometry_msgs_msg_dds__Twist_ twist{};
    twist.linear.x = command.x();
    twist.angular.z = command.y();
    check_io(dds_write(link.hw_cmd_writer, &twist), "cannot publish cmd_vel", link.ros_name);
  }
}

void Bridge::Impl::take_odometry(double t_s) {
  for (const RobotLink& link : links) {
    if (link.hw_odom_reader <= 0) continue;
    // A loan of the reader's own buffer (samples[0] null): the strings of the messages are
    // Cyclone's, and the buffer is reused from tick to tick.
    void* samples[kOdomBatch] = {};
    dds_sample_info_t infos[kOdomBatch];
    const dds_return_t n = dds_take(link.hw_odom_reader, samples, infos, kOdomBatch, kOdomBatch);
    check_io(n, "cannot take odom", link.ros_name);
    for (dds_return_t k = n - 1; k >= 0; --k) {  // the newest valid sample
      if (!infos[k].valid_data) continue;
      const model::RobotState state =
          world_state(link.start, *static_cast<const nav_msgs_msg_dds__Odometry_*>(samples[k]));
      if (!model::is_finite(state)) continue;  // ignored, as a non-finite cmd_vel is
      simulation->set_measured_state(link.id, state, t_s);
      break;
    }
    if (n > 0) dds_return_loan(link.hw_odom_reader, samples, n);
  }
}

void Bridge::Impl::report_losses(const sim::Simulation& sim) {
  for (const sim::FaultEvent& e : sim.fault_events()) {
    if (e.kind != scenario::FaultKind::lost) continue;
    for (RobotLink& link : links) {
      if (link.id != e.robot_id || link.lost_reported) continue;
      link.lost_reported = true;
      const sim::RobotModel& robot = sim.model()->robots[link.index];
      std::cerr << "fleetform: robot '" << robot.name << "' lost at t = " << e.t_s
                << " s: no odometry on /" << link.ros_name << "/odom for more than "
                << robot.hardware_timeout_s
                << " s (hardware_timeout); it is sent (0, 0) and the formation re-forms without "
                   "it\n";
    }
  }
}

void Bridge::Impl::pace(double t_s) const {
  if (options.realtime_factor <= 0.0) return;
  const auto due = wall_start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                    std::chrono::duration<double>(t_s / options.realtime_factor));
  std::this_thread::sleep_until(due);
}

Bridge::Bridge(BridgeOptions options) : impl_(std::make_unique<Impl>()) {
  options.validate();
  impl_->options = options;
}

Bridge::~Bridge() = default;

void Bridge::attach(sim::Simulation& simulation) {
  if (impl_->simulation) throw std::logic_error("Bridge::attach: already attached");
  for (const sim::RobotModel& robot : simulation.model()->robots) {
    if (robot.is_hardware() && impl_->options.realtime_factor != 1.0) {
      throw std::invalid_argument(
          "robot '" + robot.name +
          "' is a real robot (hardware: ros2): a run with real robots is paced to the wall "
          "clock, so the realtime factor must be 1 (got " +
          std::to_string(impl_->options.realtime_factor) + ")");
    }
  }
  impl_->participant = make_participant(impl_->options.network);
  impl_->make_links(simulation);
  simulation.add_observer(*this);  // throws std::logic_error once stepping began
  impl_->simulation = &simulation;
}

void Bridge::on_start(const sim::Simulation& simulation) {
  impl_->wall_start = std::chrono::steady_clock::now();
  impl_->publish_clock(simulation.time_s());
}

void Bridge::on_log(const sim::Simulation& simulation) {
  Impl& b = *impl_;
  const double t_s = simulation.time_s();
  const std::vector<sim::RobotView>& views = simulation.robots();
  std::uint32_t count = 0;
  for (const RobotLink& link : b.links) {
    const sim::RobotView& view = views[link.index];
    if (!view.in_world) continue;
    fill_transform(t_s, b.world_frame, link.frames.odom, link.start, b.transforms[count++]);
    if (link.odom_writer <= 0) continue;  // a real robot publishes its own odom and base_link
    nav_msgs_msg_dds__Odometry_ odom{};
    fill_odometry(t_s, link.frames, link.start, view.state, odom);
    check_io(dds_write(link.odom_writer, &odom), "cannot publish odom", link.ros_name);
    fill_transform(t_s, link.frames.odom, link.frames.base_link,
                   relative_pose(link.start, Vec3(view.state.x, view.state.y, view.state.theta)),
                   b.transforms[count++]);
  }
  if (count == 0) return;
  tf2_msgs_msg_dds__TFMessage_ tf{};
  tf.transforms._maximum = count;
  tf.transforms._length = count;
  tf.transforms._buffer = b.transforms.data();
  tf.transforms._release = false;
  check_io(dds_write(b.tf_writer, &tf), "cannot publish /tf");
}

void Bridge::on_tick(const sim::Simulation& simulation) {
  const double t_s = simulation.time_s();
  impl_->publish_clock(t_s);
  // The lidar stage scans at the start of every lidar_ticks-th control tick: after tick k + 1
  // is done, the scan of tick k (taken at k dt_control) is the latest.
  const long long done = simulation.tick();
  const double dt_control = simulation.scenario().dt.control;
  for (RobotLink& link : impl_->links) {
    if (link.lidar_ticks <= 0 || (done - 1) % link.lidar_ticks != 0) continue;
    const std::span<const double> ranges = simulation.scan(link.index);
    // An empty scan: the robot is out of the world (removed, not yet joined).
    if (ranges.size() != link.scan_ranges.size()) continue;
    for (std::size_t k = 0; k < ranges.size(); ++k)
      link.scan_ranges[k] = static_cast<float>(ranges[k]);
    publish_scan(link.index, static_cast<double>(done - 1) * dt_control, link.scan_view);
  }
  impl_->take_commands(t_s);
  // Real robots: the command of this tick goes out now; the odometry that arrived by this tick's
  // wall time is the measured state the next tick's commands start from.
  impl_->report_losses(simulation);
  impl_->send_hardware_commands(simulation, false);
  impl_->pace(t_s);
  impl_->take_odometry(t_s);
}

void Bridge::on_finish(const sim::Simulation& simulation, sim::Status) {
  // A real robot must not drive on with its last command when the run ends.
  impl_->send_hardware_commands(simulation, true);
}

void Bridge::publish_scan(std::size_t robot, double t_s, const ScanView& scan) {
  Impl& b = *impl_;
  if (!b.simulation) throw std::logic_error("Bridge::publish_scan: not attached");
  RobotLink* link = nullptr;
  for (RobotLink& l : b.links) {
    if (l.index == robot) link = &l;
  }
  if (!link) throw std::out_of_range("Bridge::publish_scan: no robot with a body at that index");
  if (link->scan_writer <= 0) {
    const dds_entity_t p = b.participant.get();
    const std::string topic = "/" + link->ros_name + "/scan";
    link->scan_writer = make_writer(p, make_topic(p, &sensor_msgs_msg_dds__LaserScan__desc, topic),
                                    sensor_data_qos(), topic);
  }
  sensor_msgs_msg_dds__LaserScan_ msg{};
  fill_laser_scan(t_s, link->frames.base_link, scan, msg);
  check_io(dds_write(link->scan_writer, &msg), "cannot publish scan", link->ros_name);
}

std::uint64_t Bridge::commands_received() const {
  return impl_->commands;
}

}  // namespace fleetform::ros2
