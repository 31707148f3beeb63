// The plant stage: every robot's true motion over one control period (docs/design.md §2), and
// the divergence check of the new states.
#include "fleetform/model/plant.hpp"

#include <algorithm>
#include <cmath>

#include "fleetform/model/plant_batch.hpp"
#include "fleetform/slam/sensors.hpp"
#include "sim/stages/real_robot.hpp"
#include "sim/stages/stages.hpp"

namespace fleetform::sim {
namespace {

/// Speeds beyond this are treated as divergence (m/s, rad/s): no robot of this kind moves so.
constexpr double kAbsurdSpeed = 1e6;
/// Block sub-steps per parallel task (an RK4 step costs 0.05-0.2 us).
constexpr std::size_t kPhysicsBlockSteps = 32;

bool state_failed(const model::RobotState& s) {
  return !model::is_finite(s) || std::abs(s.v) > kAbsurdSpeed || std::abs(s.omega) > kAbsurdSpeed;
}

const model::DisturbanceTrig* trig_of(const Model& m, const Data& d, std::size_t i) {
  const int slot = m.robots[i].disturbance_slot;
  return slot < 0 ? nullptr : &d.trig[static_cast<std::size_t>(slot * m.substeps)];
}

bool is_slam_leader(const Model& m, std::size_t i) {
  return m.slam_leader.valid() && m.slam_leader.index() == i;
}

/// A real robot moves by itself; its state is measured (Simulation::set_measured_state). Until
/// the next odometry replaces it, it is predicted: its base is taken to drive the command it was
/// just sent (the control stage's, the same one Simulation::hardware_command gives) as a
/// unicycle, from the later of the tick's start and the measurement's stamp to the tick's end,
/// so that the next command starts from where the robot is now rather than from the pose of a
/// stale odometry. A measurement stamped at the tick's end (or later) is not moved. One that
/// waits for its first odometry (sent (0, 0)), or is lost or stopped, stays where it is.
void predict_real_robot(const Model& m, Data& d, double t_s, std::size_t i) {
  RobotData& r = d.robots[i];
  if (!r.measured || r.halted || !r.in_world) return;
  const double end_s = t_s + m.scenario.dt.control;
  const double from_s = std::max(t_s, r.measured_stamp_s);
  if (from_s >= end_s) return;
  r.state = unicycle_arc(r.state, r.velocity_command, end_s - from_s);
}

/// One robot's sub-steps: the idealised robot's exact arc or the plant's RK4 (model::rk4_step,
/// with the shared disturbance sines: the same bits as the batch).
void physics_scalar(const Model& m, Data& d, double t_s, std::size_t i) {
  if (!m.robots[i].has_body()) return;
  if (m.robots[i].is_hardware()) {
    predict_real_robot(m, d, t_s, i);
    return;
  }
  RobotData& r = d.robots[i];
  const double h = m.scenario.dt.physics;
  double v_sum = 0.0, w_sum = 0.0;
  if (r.ideal_kinematic) {
    // The idealised robot: v = v_c instantly, pose integrated exactly along the arc.
    r.state.v = r.velocity_command.x();
    r.state.omega = r.velocity_command.y();
  }
  const model::DisturbanceTrig* trig_i = trig_of(m, d, i);
  static const model::DisturbanceTrig kNoTrig;
  for (long long s = 0; s < m.substeps; ++s) {
    const double ts = t_s + s * h;
    if (r.ideal_kinematic) {
      const double dtheta = r.state.omega * h;
      const double mid = r.state.theta + 0.5 * dtheta;
      const double chord = std::abs(dtheta) > 1e-12 ? 2.0 * std::sin(0.5 * dtheta) / dtheta : 1.0;
      r.state.x += r.state.v * h * chord * std::cos(mid);
      r.state.y += r.state.v * h * chord * std::sin(mid);
      r.state.theta += dtheta;
    } else {
      r.state = model::rk4_step(m.robots[i].params, m.robots[i].phases, r.state, r.torques, ts, h,
                                trig_i ? trig_i[s] : kNoTrig);
    }
    v_sum += r.state.v;
    w_sum += r.state.omega;
  }
  if (is_slam_leader(m, i)) {
    d.slam.v_sum = v_sum;
    d.slam.omega_sum = w_sum;
  }
}

/// Robots [first, last) (at most kPlantLanes): the plants in one PlantBatch, the idealised
/// robots as in physics_scalar.
void physics_batched(const Model& m, Data& d, double t_s, std::size_t first, std::size_t last) {
  model::PlantBatch batch;
  int lane_of[model::kPlantLanes];
  int lanes = 0;
  for (std::size_t i = first; i < last; ++i) {
    const RobotData& r = d.robots[i];
    lane_of[i - first] = -1;
    if (!m.robots[i].has_body()) continue;
    if (m.robots[i].is_hardware()) {
      predict_real_robot(m, d, t_s, i);
      continue;
    }
    if (r.ideal_kinematic) {
      physics_scalar(m, d, t_s, i);
      continue;
    }
    lane_of[i - first] = lanes;
    batch.set_lane(lanes++, m.robots[i].params, m.robots[i].phases, r.state, r.torques,
                   trig_of(m, d, i));
  }
  if (lanes == 0) return;
  model::rk4_substeps(batch, t_s, m.scenario.dt.physics, static_cast<int>(m.substeps));
  for (std::size_t i = first; i < last; ++i) {
    const int lane = lane_of[i - first];
    if (lane < 0) continue;
    d.robots[i].state = batch.state(lane);
    if (is_slam_leader(m, i)) {
      d.slam.v_sum = batch.v_sum[lane];
      d.slam.omega_sum = batch.omega_sum[lane];
    }
  }
}

/// The disturbance's sines of every frequency at every sub-step, shared by the robots.
void disturbance_sines(const Model& m, Data& d, const StageContext& ctx, double t_s) {
  const double h = m.scenario.dt.physics;
  const auto steps = static_cast<std::size_t>(m.substeps);
  const std::vector<double>& frequencies = m.disturbance_frequencies_hz;
  ctx.for_ranges(frequencies.size(), std::max<std::size_t>(1, 256 / steps),
                 [&](std::size_t begin, std::size_t end) {
                   for (std::size_t f = begin; f < end; ++f) {
                     for (std::size_t s = 0; s < steps; ++s) {
                       d.trig[f * steps + s] = model::disturbance_trig(
                           frequencies[f], t_s + static_cast<double>(s) * h, h);
                     }
                   }
                 });
}

}  // namespace

namespace stages {

bool plant(const Model& m, Data& d, const StageContext& ctx) {
  const double t_s = static_cast<double>(d.tick) * m.scenario.dt.control;
  const std::size_t n = d.robots.size();
  const auto steps = static_cast<std::size_t>(m.substeps);
  disturbance_sines(m, d, ctx, t_s);
  // Blocks of model::kPlantLanes consecutive robots: a batch is always the same 8 robots, so the
  // outputs do not depend on the threads.
  const std::size_t lanes = model::kPlantLanes;
  const std::size_t blocks = (n + lanes - 1) / lanes;
  const int grain_option = ctx.options->grain;
  const std::size_t grain = grain_option > 0
                                ? (static_cast<std::size_t>(grain_option) + lanes - 1) / lanes
                                : std::max<std::size_t>(1, kPhysicsBlockSteps / steps);
  const bool batched = ctx.options->batched_plant;
  ctx.for_ranges(blocks, grain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t b = begin; b < end; ++b) {
      const std::size_t first = b * lanes, last = std::min(n, first + lanes);
      if (batched) {
        physics_batched(m, d, t_s, first, last);
      } else {
        for (std::size_t i = first; i < last; ++i) physics_scalar(m, d, t_s, i);
      }
      for (std::size_t i = first; i < last; ++i) d.failed[i] = state_failed(d.robots[i].state);
    }
  });
  if (m.slam_leader.valid()) {
    // Encoder increments over the control period give the mean body velocities.
    const double substeps = static_cast<double>(m.substeps);
    d.slam.last_odometry = slam::measure_odometry(
        d.slam.v_sum / substeps, d.slam.omega_sum / substeps,
        m.robots[m.slam_leader.index()].params.half_track, m.scenario.leader->slam, d.slam.rng);
  }
  return true;
}

bool check_states(const Model& m, Data& d, const StageContext&) {
  const int bad = first_failed(d);
  if (bad < 0) return true;
  // The time of the new state (t + dt, as the state belongs to the end of the period).
  d.divergence = {bad, static_cast<double>(d.tick) * m.scenario.dt.control + m.scenario.dt.control,
                  "state is not finite"};
  return false;
}

}  // namespace stages

int first_failed(const Data& d) {
  const auto it = std::find(d.failed.begin(), d.failed.end(), std::uint8_t{1});
  return it == d.failed.end() ? -1 : static_cast<int>(it - d.failed.begin());
}

}  // namespace fleetform::sim
