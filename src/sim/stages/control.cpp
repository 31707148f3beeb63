// The control stage: the followers' field references (formation_field.cpp), then the kinematic
// law turns each robot's reference into a commanded body velocity, its dynamic controller into
// wheel torques, saturated at the motors' limit (docs/design.md §3). In blocks of
// control::kNetLanes consecutive robots, in parallel; the nn_velocity controllers of a block run
// together in its NnVelocityBatch when the batched kernels are in use (docs/benchmarks.md). A
// controller that is not thread-safe (a Python one) runs after that pass on the stepping thread.
// A non-finite command stops the run.
#include <algorithm>
#include <cmath>
#include <vector>

#include "fleetform/control/kinematic_law.hpp"
#include "sim/stages/real_robot.hpp"
#include "sim/stages/stages.hpp"

namespace fleetform::sim {
namespace {

constexpr std::size_t kLanes = control::kNetLanes;

bool finite(const Vec2& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y());
}

/// The kinematic law of robot i and what its dynamic controller is given.
control::ControlInput control_input(const Model& m, const RobotData& r, std::size_t i, double t_s) {
  control::ControlInput input;
  input.t_s = t_s;
  input.dt_s = m.scenario.dt.control;
  input.state = r.estimate;
  if (m.robots[i].source == scenario::ReferenceSource::ros2) {
    // The commanded body velocity is v_c itself (held over the tick: no v_c').
    input.command.velocity = velocity_input(m.robots[i], r, t_s);
  } else {
    input.command = control::kinematic_command(m.robots[i].kinematic, m.robots[i].params.lookahead,
                                               r.estimate, r.reference);
  }
  input.reference = r.reference;
  return input;
}

/// Saturation of robot i's wheel torques. False if its command is not finite.
bool actuate(const Model& m, RobotData& r, std::size_t i, const control::ControlInput& input,
             const control::ControlOutput& out) {
  if (r.ideal_kinematic) {
    r.velocity_command = out.velocity;
    r.torques = Vec2::Zero();
  } else {
    r.torques = model::saturate_torques(out.wheel_torques, m.robots[i].params.max_wheel_torque);
  }
  return finite(r.torques) && finite(r.velocity_command) && finite(input.command.velocity);
}

/// Robots [first, last) (one block): each with its own controller, or together in the block's
/// batch.
void control_block(const Model& m, Data& d, std::size_t block, double t_s) {
  const std::size_t first = block * kLanes, last = std::min(d.robots.size(), first + kLanes);
  formation_field(m, d, first, last);  // the followers' references first
  control::NnVelocityBatch* batch =
      block < d.nn_batches.size() ? d.nn_batches[block].get() : nullptr;
  std::array<control::ControlInput, kLanes> inputs;
  std::array<const control::ControlInput*, kLanes> batched{};
  bool any_batched = false;
  for (std::size_t i = first; i < last; ++i) {
    RobotData& r = d.robots[i];
    d.failed[i] = 0;
    if (r.halted || !m.robots[i].has_body()) continue;  // no torque
    control::ControlInput& input = inputs[i - first];
    input = control_input(m, r, i, t_s);
    if (m.robots[i].is_hardware()) {
      // A real robot is sent the kinematic law's v_c within its limit (its base tracks it;
      // while it waits for its first odometry Simulation::hardware_command gives (0, 0)).
      r.velocity_command =
          limited_command(input.command.velocity, m.robots[i].hardware_max_speed_mps,
                          m.robots[i].hardware_max_turn_rate_radps);
      r.torques = Vec2::Zero();
      d.failed[i] = finite(r.velocity_command) ? 0 : 1;
      continue;
    }
    if (r.on_caller_thread) continue;  // after the parallel pass (control_on_caller)
    if (batch && r.in_nn_batch) {
      batched[i - first] = &input;
      any_batched = true;
      continue;
    }
    d.failed[i] = actuate(m, r, i, input, r.controller->compute(input)) ? 0 : 1;
  }
  if (!any_batched) {
    for (std::size_t i = first; i < last; ++i) note_torques(m, d, i);
    return;
  }
  std::array<Vec2, kLanes> torques;
  batch->compute(batched, torques);
  for (std::size_t i = first; i < last; ++i) {
    if (!batched[i - first]) continue;
    control::ControlOutput out;
    out.wheel_torques = torques[i - first];
    d.failed[i] = actuate(m, d.robots[i], i, inputs[i - first], out) ? 0 : 1;
  }
  for (std::size_t i = first; i < last; ++i) note_torques(m, d, i);
}

/// The robots whose controller is not thread-safe, one after another on this thread (the one
/// that steps the simulation), in robot order: the same calls in the same order for any thread
/// count.
void control_on_caller(const Model& m, Data& d, double t_s) {
  for (const std::size_t i : d.caller_controllers) {
    RobotData& r = d.robots[i];
    if (r.halted || !m.robots[i].has_body() || m.robots[i].is_hardware()) continue;
    const control::ControlInput input = control_input(m, r, i, t_s);
    d.failed[i] = actuate(m, r, i, input, r.controller->compute(input)) ? 0 : 1;
    note_torques(m, d, i);
  }
}

}  // namespace

namespace stages {

bool control(const Model& m, Data& d, const StageContext& ctx) {
  const double t_s = static_cast<double>(d.tick) * m.scenario.dt.control;
  const std::size_t blocks = (d.robots.size() + kLanes - 1) / kLanes;
  const std::size_t grain = (ctx.grain_or(kControlGrain) + kLanes - 1) / kLanes;
  ctx.for_ranges(blocks, grain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t b = begin; b < end; ++b) control_block(m, d, b, t_s);
  });
  control_on_caller(m, d, t_s);
  const int bad = first_failed(d);
  if (bad < 0) return true;
  d.divergence = {bad, t_s, "produced a non-finite command"};
  return false;
}

}  // namespace stages

void note_torques(const Model& m, Data& d, std::size_t i) {
  const RobotData& r = d.robots[i];
  if (!m.robots[i].has_body() || r.ideal_kinematic) {
    d.torque_tally[i] = 0;  // no torques of its own: not in the sums
    return;
  }
  d.torque_sq[i] = r.torques.squaredNorm();
  const double limit = m.robots[i].params.max_wheel_torque * (1.0 - 1e-12);
  d.torque_tally[i] = static_cast<std::uint8_t>(1 + (std::abs(r.torques.x()) >= limit) +
                                                (std::abs(r.torques.y()) >= limit));
}

void setup_nn_batches(const Model& m, Data& d) {
  const std::size_t n = d.robots.size();
  d.nn_batches.clear();
  d.nn_batches.resize((n + kLanes - 1) / kLanes);
  for (std::size_t i = 0; i < n; ++i) {
    RobotData& r = d.robots[i];
    if (!m.robots[i].has_body() || !r.controller) continue;
    const std::optional<control::NnVelocityLaw> law = r.controller->nn_velocity_law();
    if (!law || !law->net) continue;
    std::unique_ptr<control::NnVelocityBatch>& batch = d.nn_batches[i / kLanes];
    if (!batch) batch = std::make_unique<control::NnVelocityBatch>(law->net->hidden());
    if (!batch->fits(*law)) continue;  // another shape: its own controller
    batch->set_lane(static_cast<int>(i % kLanes), *law);
    r.in_nn_batch = true;
  }
}

void leave_nn_batch(Data& d, std::size_t i) {
  RobotData& r = d.robots[i];
  if (!r.in_nn_batch) return;
  d.nn_batches[i / kLanes]->clear_lane(static_cast<int>(i % kLanes));
  r.in_nn_batch = false;
}

void set_caller_thread(Data& d, std::size_t i, bool on_caller) {
  RobotData& r = d.robots[i];
  if (r.on_caller_thread == on_caller) return;
  r.on_caller_thread = on_caller;
  std::vector<std::size_t>& list = d.caller_controllers;
  const auto at = std::lower_bound(list.begin(), list.end(), i);
  if (on_caller) {
    list.insert(at, i);
  } else {
    list.erase(at);
  }
}

std::optional<control::WeightNorms> weight_norms(const Data& d, std::size_t i) {
  const RobotData& r = d.robots[i];
  if (r.in_nn_batch) return d.nn_batches[i / kLanes]->weight_norms(static_cast<int>(i % kLanes));
  return r.controller ? r.controller->weight_norms() : std::nullopt;
}

}  // namespace fleetform::sim
