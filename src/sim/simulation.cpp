// The simulation loop: it only wires the stages of DESIGN.md section 1 together.
#include "fleetform/sim/simulation.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include "fleet.hpp"
#include "fleetform/formation/fields.hpp"
#include "fleetform/formation/neighbor_grid.hpp"
#include "fleetform/model/plant.hpp"
#include "fleetform/plot/plot.hpp"
#include "fleetform/slam/ekf_slam.hpp"
#include "fleetform/slam/sensors.hpp"
#include "progress.hpp"
#include "recorder.hpp"

namespace fleetform::sim {
namespace {

/// Time constant of the filter that turns the follower's field velocity into p_d'' (s). The field
/// has no analytic time derivative (it depends on every neighbour's motion), so p_d'' is a
/// first-order filtered difference -- never a raw one (DESIGN.md section 3).
constexpr double kAccelerationFilter_s = 0.05;

bool finite(const Vec2& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y());
}

void stop_diverged(RunResult& result, double t, const RobotRuntime& r, const char* what) {
  result.diverged = true;
  result.message = "simulation diverged at t = " + std::to_string(t) + " s: robot '" + r.name +
                   "' " + what + " (controller " + r.controller_type + ")";
}

struct SlamRuntime {
  slam::SlamConfig config;
  std::unique_ptr<slam::EkfSlam> filter;
  std::vector<Vec2> landmarks;
  std::vector<slam::LandmarkObservation> observations;
  Rng rng{1};
  int leader = -1;
  long long ticks_per_scan = 1;
  slam::OdometryReading last_odometry;
  std::vector<std::uint8_t> observed;  // per true landmark: seen at least once
  int observed_count = 0;
};

class Simulation {
 public:
  Simulation(const scenario::Scenario& sc, const RunOptions& options)
      : sc_(sc),
        options_(options),
        fleet_(build_fleet(sc)),
        noise_rng_(Rng::derive_seed(sc.seed, 1u << 20)) {
    const std::size_t n = fleet_.robots.size();
    control_points_.resize(n);
    axles_.resize(n);
    body_radii_.resize(n);
    pair_repulsive_.resize(n);
    obstacles_.reserve(sc.world.obstacles.size());
    for (const scenario::Obstacle& o : sc.world.obstacles)
      obstacles_.push_back({o.center, o.radius});
    double max_lookahead = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const RobotRuntime& r = fleet_.robots[i];
      body_radii_[i] = r.body_radius_m();
      pair_repulsive_[i] = r.role == Role::follower ? 1 : 0;
      max_lookahead = std::max(max_lookahead, r.params.lookahead);
    }
    max_lookahead_ = max_lookahead;
    grid_.set_cell_size(sc.formation.sensing_range);
    grid_.reserve(n);
    substeps_ = std::lround(sc.dt.control / sc.dt.physics);
    log_every_ = std::lround(sc.dt.log / sc.dt.control);
    setup_slam();
    setup_slots();
  }

  RunResult run() {
    std::filesystem::create_directories(options_.output_dir);
    remove_previous_outputs();
    {
      std::ofstream yaml(options_.output_dir / "scenario.yaml", std::ios::binary);
      yaml << scenario::to_yaml(sc_);
    }
    write_fleet_csv();
    Recorder recorder(sc_, fleet_, options_.output_dir, slam_.filter != nullptr);
    const auto wall_start = std::chrono::steady_clock::now();
    const long long ticks = std::llround(sc_.duration / sc_.dt.control);
    Progress progress(ticks, options_.progress && !options_.quiet && isatty(2));
    RunResult result;
    double t = 0.0;
    long long k = 0;
    for (; k <= ticks; ++k) {
      t = k * sc_.dt.control;
      if (!control_tick(t, result)) break;
      if (k % log_every_ == 0) recorder.log(t, fleet_, slam_view());
      if (k == ticks) break;
      recorder.control_tick(fleet_);
      physics(t);
      if (!check_finite(t + sc_.dt.control, result)) break;
      estimate(k + 1);
      progress.update(k + 1);
    }
    progress.done();
    result.stopped_at_s = t;
    result.metrics = recorder.finish(t, fleet_, slam_view());
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    result.metrics["wall_time_s"] = wall;
    if (result.diverged) {
      result.metrics["diverged"] = true;
      result.metrics["divergence"] = result.message;
    }
    {
      std::ofstream json(options_.output_dir / "metrics.json", std::ios::binary);
      json << result.metrics.dump(2) << "\n";
    }
    if (options_.figures && (sc_.output.plots || sc_.output.replay) && sc_.output.robots_csv) {
      const plot::RunData run = plot::load_run(options_.output_dir);  // read once for both
      if (sc_.output.plots) plot::render_figures(run);
      if (sc_.output.replay) plot::write_replay(run);
    }
    return result;
  }

 private:
  /// A folder reused for another run must not keep files this run does not write (e.g. the
  /// slam.csv of an earlier SLAM run): only fleetform's own file names are removed.
  void remove_previous_outputs() {
    const std::filesystem::path& dir = options_.output_dir;
    for (const char* name : {"scenario.yaml", "robots.csv", "fleet.csv", "nn.csv", "formation.csv",
                             "slam.csv", "landmarks.csv", "metrics.json", "replay.html"}) {
      std::filesystem::remove(dir / name);
    }
    if (std::filesystem::is_directory(dir / "plots")) {
      for (const auto& entry : std::filesystem::directory_iterator(dir / "plots")) {
        const auto ext = entry.path().extension();
        if (ext == ".png" || ext == ".svg") std::filesystem::remove(entry.path());
      }
    }
  }

  void setup_slam() {
    if (!sc_.leader || !sc_.leader->slam.enabled) return;
    slam_.config = sc_.leader->slam;
    slam_.landmarks = sc_.world.landmarks;
    const scenario::LandmarkField& g = sc_.world.generate_landmarks;
    if (g.count > 0) {
      Rng landmark_rng(Rng::derive_seed(sc_.seed, 1u << 21));
      const std::vector<Vec2> generated = slam::generate_landmarks(
          g.count, g.min_corner, g.max_corner, g.min_separation, landmark_rng);
      if (static_cast<int>(generated.size()) < g.count) {
        throw std::runtime_error(
            "world.generate_landmarks: only " + std::to_string(generated.size()) + " of " +
            std::to_string(g.count) + " landmarks fit the rectangle at that min_separation");
      }
      slam_.landmarks.insert(slam_.landmarks.end(), generated.begin(), generated.end());
    }
    slam_.observations.reserve(slam_.landmarks.size());
    slam_.observed.assign(slam_.landmarks.size(), 0);
    slam_.rng = Rng(Rng::derive_seed(sc_.seed, 1u << 22));
    slam_.leader = fleet_.groups.front().leader;  // squads share one SLAM leader: the first
    const RobotRuntime& leader = fleet_.robots[slam_.leader];
    slam_.filter =
        std::make_unique<slam::EkfSlam>(slam_.config, leader.params.half_track,
                                        Vec3(leader.state.x, leader.state.y, leader.state.theta));
    slam_.ticks_per_scan =
        std::max<long long>(1, std::llround(1.0 / (slam_.config.sensor.rate * sc_.dt.control)));
    // First scan at t = 0 so the map starts from the initial view.
    scan();
  }

  void setup_slots() {
    if (!sc_.formation.fixed_orientation) return;
    for (const Group& g : fleet_.groups) {
      std::vector<Vec2> points;
      for (int f : g.followers) points.push_back(fleet_.robots[f].control_point());
      std::vector<int> slots(points.size());
      const RobotRuntime& leader = fleet_.robots[g.leader];
      formation::assign_slots(points, leader.control_point(), g.target_radius_m,
                              sc_.formation.orientation, slots);
      for (std::size_t k = 0; k < g.followers.size(); ++k)
        fleet_.robots[g.followers[k]].slot = slots[k];
    }
  }

  std::optional<SlamView> slam_view() const {
    if (!slam_.filter) return std::nullopt;
    return SlamView{slam_.filter.get(), &fleet_.robots[slam_.leader], slam_.landmarks,
                    slam_.observed_count};
  }

  void write_fleet_csv() {
    io::CsvWriter csv(options_.output_dir / "fleet.csv",
                      "robot,name,role,group,body_radius_m,lookahead_m,controller");
    for (std::size_t i = 0; i < fleet_.robots.size(); ++i) {
      const RobotRuntime& r = fleet_.robots[i];
      csv.field(static_cast<int>(i)).field(r.name).field(role_name(r.role)).field(r.group);
      csv.field(r.body_radius_m()).field(r.params.lookahead);
      csv.field(r.has_body() ? std::string_view(r.controller_type) : std::string_view("none"));
      csv.end_row();
    }
  }

  /// Sense + estimate + reference + track + actuate at time t. False if the run must stop.
  bool control_tick(double t, RunResult& result) {
    for (RobotRuntime& r : fleet_.robots) {
      if (r.role == Role::virtual_leader) update_virtual_leader(r, t);
    }
    for (std::size_t i = 0; i < fleet_.robots.size(); ++i) {
      const RobotRuntime& r = fleet_.robots[i];
      control_points_[i] = r.control_point();
      axles_[i] = Vec2(r.state.x, r.state.y);
    }
    // References of robots with a path (leaders, standalone robots).
    for (RobotRuntime& r : fleet_.robots) {
      if (r.path && r.role != Role::virtual_leader) r.reference = r.path->sample(t);
    }
    if (!fleet_.groups.empty()) follower_references();
    // Track + actuate.
    for (RobotRuntime& r : fleet_.robots) {
      if (!r.has_body()) continue;
      const control::KinematicCommand command =
          control::kinematic_command(r.kinematic, r.params.lookahead, r.estimate, r.reference);
      control::ControlInput input;
      input.t_s = t;
      input.dt_s = sc_.dt.control;
      input.state = r.estimate;
      input.command = command;
      input.reference = r.reference;
      const control::ControlOutput out = r.controller->compute(input);
      if (out.sets_velocity) {
        r.velocity_command = out.velocity;
        r.torques = Vec2::Zero();
      } else {
        r.torques = model::saturate_torques(out.wheel_torques, r.params.max_wheel_torque);
      }
      if (!finite(r.torques) || !finite(r.velocity_command) || !finite(command.velocity)) {
        stop_diverged(result, t, r, "produced a non-finite command");
        return false;
      }
    }
    return true;
  }

  /// Reference stage of the followers: potential field + leader feed-forward (DESIGN.md section 4).
  void follower_references() {
    grid_.build(control_points_);
    const double dt = sc_.dt.control;
    for (const Group& g : fleet_.groups) {
      const RobotRuntime& leader = fleet_.robots[g.leader];
      // Broadcast: the leader's own estimate of its control point and of its velocity.
      Vec2 broadcast_point, broadcast_velocity;
      if (leader.role == Role::virtual_leader) {
        broadcast_point = leader.reference.point;
        broadcast_velocity = leader.reference.point_velocity;
      } else {
        broadcast_point = model::control_point(leader.estimate, leader.params.lookahead);
        broadcast_velocity =
            model::control_point_velocity(leader.estimate, leader.params.lookahead);
      }
      const Vec2 true_centre = control_points_[g.leader];
      formation::FieldContext ctx;
      ctx.config = &sc_.formation;
      ctx.target_radius_m = g.target_radius_m;
      ctx.group_size = static_cast<int>(g.followers.size());
      ctx.centre_velocity = broadcast_velocity;
      ctx.control_points = control_points_;
      ctx.axles = axles_;
      ctx.body_radii_m = body_radii_;
      ctx.pair_repulsive = pair_repulsive_;
      ctx.grid = &grid_;
      ctx.obstacles = obstacles_;
      ctx.max_lookahead_m = max_lookahead_;
      Rng* noise = sc_.formation.sensing_noise > 0.0 ? &noise_rng_ : nullptr;
      for (int f : g.followers) {
        RobotRuntime& r = fleet_.robots[f];
        const Vec2 own = control_points_[f];
        // Relative sensing of the leader when it is within S_r, else its broadcast (issue 3).
        const bool sees_leader = (true_centre - own).norm() <= sc_.formation.sensing_range;
        ctx.centre = sees_leader ? true_centre : broadcast_point;
        const bool virtual_mode =
            sc_.formation.reference_mode == formation::ReferenceMode::virtual_point;
        if (virtual_mode && !r.reference_started) r.virtual_point = own;
        const Vec2 eval = virtual_mode ? r.virtual_point : own;
        const Vec2 velocity =
            formation::desired_point_velocity(ctx, f, eval, axles_[f], r.slot, noise);
        if (r.reference_started) {
          const Vec2 raw = (velocity - r.previous_desired_velocity) / dt;
          r.filtered_acceleration +=
              (dt / (kAccelerationFilter_s + dt)) * (raw - r.filtered_acceleration);
        }
        r.previous_desired_velocity = velocity;
        r.reference_started = true;
        r.reference.point = eval;
        r.reference.point_velocity = velocity;
        r.reference.point_acceleration = r.filtered_acceleration;
        r.reference.point_jerk = Vec2::Zero();
        if (virtual_mode) r.virtual_point += dt * velocity;  // holonomic point under the field
      }
    }
  }

  /// RK4 over the physics sub-steps with the torques held (DESIGN.md section 2).
  void physics(double t) {
    const double h = sc_.dt.physics;
    for (std::size_t i = 0; i < fleet_.robots.size(); ++i) {
      RobotRuntime& r = fleet_.robots[i];
      if (!r.has_body()) continue;
      double v_sum = 0.0, w_sum = 0.0;
      if (r.ideal_kinematic) {
        // The idealised robot: v = v_c instantly, pose integrated exactly along the arc.
        r.state.v = r.velocity_command.x();
        r.state.omega = r.velocity_command.y();
      }
      for (long long s = 0; s < substeps_; ++s) {
        const double ts = t + s * h;
        if (r.ideal_kinematic) {
          const double dtheta = r.state.omega * h;
          const double mid = r.state.theta + 0.5 * dtheta;
          const double chord =
              std::abs(dtheta) > 1e-12 ? 2.0 * std::sin(0.5 * dtheta) / dtheta : 1.0;
          r.state.x += r.state.v * h * chord * std::cos(mid);
          r.state.y += r.state.v * h * chord * std::sin(mid);
          r.state.theta += dtheta;
        } else {
          r.state = model::rk4_step(r.params, r.phases, r.state, r.torques, ts, h);
        }
        v_sum += r.state.v;
        w_sum += r.state.omega;
      }
      if (static_cast<int>(i) == slam_.leader) {
        // Encoder increments over the control period give the mean body velocities.
        slam_.last_odometry = slam::measure_odometry(v_sum / substeps_, w_sum / substeps_,
                                                     r.params.half_track, slam_.config, slam_.rng);
      }
    }
  }

  bool check_finite(double t, RunResult& result) {
    for (const RobotRuntime& r : fleet_.robots) {
      if (!model::is_finite(r.state) || std::abs(r.state.v) > 1e6 ||
          std::abs(r.state.omega) > 1e6) {
        stop_diverged(result, t, r, "state is not finite");
        return false;
      }
    }
    return true;
  }

  void scan() {
    const RobotRuntime& leader = fleet_.robots[slam_.leader];
    slam::sense_landmarks(Vec3(leader.state.x, leader.state.y, leader.state.theta), slam_.landmarks,
                          slam_.config.sensor, slam_.rng, slam_.observations);
    for (const slam::LandmarkObservation& o : slam_.observations) {
      if (o.true_id >= 0 && !slam_.observed[o.true_id]) {
        slam_.observed[o.true_id] = 1;
        ++slam_.observed_count;
      }
    }
    slam_.filter->update(slam_.observations);
  }

  /// Estimate stage after the physics: the SLAM leader predicts with its odometry and fuses a
  /// scan when one is due; every other robot knows its own pose (DESIGN.md section 1).
  void estimate(long long tick) {
    for (std::size_t i = 0; i < fleet_.robots.size(); ++i) {
      RobotRuntime& r = fleet_.robots[i];
      if (static_cast<int>(i) != slam_.leader) {
        r.estimate = r.state;
        continue;
      }
      slam_.filter->predict(slam_.last_odometry, sc_.dt.control);
      if (tick % slam_.ticks_per_scan == 0) scan();
      const Vec3 pose = slam_.filter->pose();
      r.estimate = model::RobotState{pose.x(), pose.y(), pose.z(), slam_.last_odometry.v,
                                     slam_.last_odometry.omega};
    }
  }

  const scenario::Scenario& sc_;
  RunOptions options_;
  Fleet fleet_;
  Rng noise_rng_;
  SlamRuntime slam_;
  std::vector<Vec2> control_points_, axles_;
  std::vector<double> body_radii_;
  std::vector<std::uint8_t> pair_repulsive_;
  std::vector<formation::CircleObstacle> obstacles_;
  double max_lookahead_ = 0.0;
  formation::NeighborGrid grid_;
  long long substeps_ = 1;
  long long log_every_ = 1;
};

}  // namespace

RunResult run_scenario(const scenario::Scenario& scenario, const RunOptions& options) {
  Simulation simulation(scenario, options);
  return simulation.run();
}

}  // namespace fleetform::sim
