// Control-area throughput: one control step = kinematic law + dynamic controller + 10 RK4 physics
// sub-steps (1 ms physics, 10 ms control) for one robot tracking a 3 m circle at 0.5 m/s under
// friction and a disturbance; and the plant RK4 step alone.
// items_per_second = control steps (resp. RK4 steps) per wall-second.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "fleetform/common/simd.hpp"
#include "fleetform/control/dynamic_controller.hpp"
#include "fleetform/control/kinematic_law.hpp"
#include "fleetform/control/nn_velocity_batch.hpp"
#include "fleetform/model/plant.hpp"
#include "fleetform/model/plant_batch.hpp"

namespace {
using namespace fleetform;

constexpr double kPhysicsDt = 0.001;
constexpr int kSubsteps = 10;

reference::Reference circle(double t) {
  const double radius = 3.0, w = 0.5 / radius, c = std::cos(w * t), s = std::sin(w * t);
  reference::Reference r;
  r.point = radius * Vec2(c, s);
  r.point_velocity = radius * w * Vec2(-s, c);
  r.point_acceleration = -radius * w * w * Vec2(c, s);
  r.point_jerk = radius * w * w * w * Vec2(s, -c);
  return r;
}

model::RobotParams plant_params() {
  model::RobotParams p;
  p.friction = {2.0, 1.0, 0.01};
  p.disturbance = {1.0, 0.5};
  return p;
}

// The ideal `kinematic` robot: pose advanced exactly along the arc with (v, w) held.
model::RobotState arc_step(model::RobotState s, double dt) {
  if (std::abs(s.omega) < 1e-12) {
    s.x += s.v * std::cos(s.theta) * dt;
    s.y += s.v * std::sin(s.theta) * dt;
    return s;
  }
  const double theta1 = s.theta + s.omega * dt, k = s.v / s.omega;
  s.x += k * (std::sin(theta1) - std::sin(s.theta));
  s.y -= k * (std::cos(theta1) - std::cos(s.theta));
  s.theta = theta1;
  return s;
}

void BM_ControlStep(benchmark::State& bench, const std::string& type, const std::string& law) {
  const model::RobotParams plant = plant_params();
  const model::DisturbancePhases phases{0.0, 1.0};
  control::KinematicLawConfig law_config;
  law_config.type = enum_from_string<control::KinematicLawType>(law);
  const control::DynamicControllerConfig config = control::dynamic_controller_config(type);
  control::ControllerModel model;
  model.nominal = plant;
  auto controller = control::make_controller(config, model, 1);
  model::RobotState state{3.0, -0.8, kPi / 2.0, 0.0, 0.0};
  double t = 0.0;
  for (auto _ : bench) {
    control::ControlInput in;
    in.t_s = t;
    in.dt_s = kSubsteps * kPhysicsDt;
    in.state = state;
    in.reference = circle(t);
    in.command = control::kinematic_command(law_config, plant.lookahead, state, in.reference);
    const control::ControlOutput out = controller->compute(in);
    if (controller->sets_velocity()) {
      state.v = out.velocity.x();
      state.omega = out.velocity.y();
      for (int i = 0; i < kSubsteps; ++i) state = arc_step(state, kPhysicsDt);
    } else {
      const Vec2 tau = model::saturate_torques(out.wheel_torques, plant.max_wheel_torque);
      for (int i = 0; i < kSubsteps; ++i) {
        state = model::rk4_step(plant, phases, state, tau, t + i * kPhysicsDt, kPhysicsDt);
      }
    }
    t += kSubsteps * kPhysicsDt;
    benchmark::DoNotOptimize(state);
  }
  bench.SetItemsProcessed(bench.iterations());
}

BENCHMARK_CAPTURE(BM_ControlStep, kinematic, std::string("kinematic"), std::string("lookahead"));
BENCHMARK_CAPTURE(BM_ControlStep, pd, std::string("pd"), std::string("lookahead"));
BENCHMARK_CAPTURE(BM_ControlStep, computed_torque, std::string("computed_torque"),
                  std::string("lookahead"));
BENCHMARK_CAPTURE(BM_ControlStep, nn_velocity, std::string("nn_velocity"),
                  std::string("lookahead"));
BENCHMARK_CAPTURE(BM_ControlStep, nn_point, std::string("nn_point"), std::string("lookahead"));
BENCHMARK_CAPTURE(BM_ControlStep, open_loop, std::string("open_loop"), std::string("lookahead"));
BENCHMARK_CAPTURE(BM_ControlStep, backstepping_pd, std::string("pd"), std::string("backstepping"));
BENCHMARK_CAPTURE(BM_ControlStep, backstepping_nn_velocity, std::string("nn_velocity"),
                  std::string("backstepping"));

// The controller alone (no physics), to separate its cost from the plant's.
void BM_ControllerOnly(benchmark::State& bench, const std::string& type) {
  const control::DynamicControllerConfig config = control::dynamic_controller_config(type);
  control::ControllerModel model;
  auto controller = control::make_controller(config, model, 1);
  control::ControlInput in;
  in.state = model::RobotState{3.0, -0.8, 1.5, 0.4, 0.1};
  in.reference = circle(0.3);
  in.command = control::kinematic_command({}, 0.8, in.state, in.reference);
  for (auto _ : bench) {
    benchmark::DoNotOptimize(controller->compute(in));
  }
  bench.SetItemsProcessed(bench.iterations());
}
BENCHMARK_CAPTURE(BM_ControllerOnly, pd, std::string("pd"));
BENCHMARK_CAPTURE(BM_ControllerOnly, nn_velocity, std::string("nn_velocity"));
BENCHMARK_CAPTURE(BM_ControllerOnly, nn_point, std::string("nn_point"));

void BM_KinematicLaw(benchmark::State& bench, const std::string& law) {
  control::KinematicLawConfig config;
  config.type = enum_from_string<control::KinematicLawType>(law);
  const model::RobotState state{3.0, -0.8, 1.5, 0.4, 0.1};
  const reference::Reference ref = circle(0.3);
  for (auto _ : bench) {
    benchmark::DoNotOptimize(control::kinematic_command(config, 0.8, state, ref));
  }
  bench.SetItemsProcessed(bench.iterations());
}
BENCHMARK_CAPTURE(BM_KinematicLaw, lookahead, std::string("lookahead"));
BENCHMARK_CAPTURE(BM_KinematicLaw, backstepping, std::string("backstepping"));

void BM_PlantRk4Step(benchmark::State& bench) {
  const model::RobotParams plant = plant_params();
  const model::DisturbancePhases phases{0.0, 1.0};
  model::RobotState state{3.0, -0.8, kPi / 2.0, 0.1, 0.05};
  const Vec2 tau(0.3, 0.2);
  double t = 0.0;
  for (auto _ : bench) {
    state = model::rk4_step(plant, phases, state, tau, t, kPhysicsDt);
    t += kPhysicsDt;
    benchmark::DoNotOptimize(state);
  }
  bench.SetItemsProcessed(bench.iterations());
}
BENCHMARK(BM_PlantRk4Step);

/// The same step with the disturbance's sines given (shared by robots of one frequency).
void BM_PlantRk4StepSharedTrig(benchmark::State& bench) {
  const model::RobotParams plant = plant_params();
  const model::DisturbancePhases phases{0.0, 1.0};
  model::RobotState state{3.0, -0.8, kPi / 2.0, 0.1, 0.05};
  const Vec2 tau(0.3, 0.2);
  const model::DisturbanceTrig trig =
      model::disturbance_trig(plant.disturbance.frequency, 0.0, kPhysicsDt);
  for (auto _ : bench) {
    state = model::rk4_step(plant, phases, state, tau, 0.0, kPhysicsDt, trig);
    benchmark::DoNotOptimize(state);
  }
  bench.SetItemsProcessed(bench.iterations());
}
BENCHMARK(BM_PlantRk4StepSharedTrig);

/// model::kPlantLanes robots stepped together (plant_batch.hpp), 10 sub-steps per call; items =
/// robot RK4 steps. Argument: 0 = the CPU's widest kernel, 1 = SSE2, 2 = AVX2, 3 = AVX-512F.
void BM_PlantBatchRk4Step(benchmark::State& bench) {
  const model::RobotParams plant = plant_params();
  const int substeps = 10;
  std::vector<model::DisturbanceTrig> trig;
  for (int s = 0; s < substeps; ++s) {
    trig.push_back(
        model::disturbance_trig(plant.disturbance.frequency, s * kPhysicsDt, kPhysicsDt));
  }
  model::PlantBatch batch;
  for (int lane = 0; lane < model::kPlantLanes; ++lane) {
    batch.set_lane(lane, plant, model::DisturbancePhases{0.1 * lane, 1.0},
                   model::RobotState{3.0, -0.8, kPi / 2.0 + lane, 0.1, 0.05}, Vec2(0.3, 0.2),
                   trig.data());
  }
  const char* isas[] = {nullptr, "sse2", "avx2", "avx512f"};
  const char* isa = isas[bench.range(0)];
  for (auto _ : bench) {
    model::rk4_substeps(batch, 0.0, kPhysicsDt, substeps, isa);
    benchmark::DoNotOptimize(batch);
  }
  bench.SetItemsProcessed(bench.iterations() * model::kPlantLanes * substeps);
  bench.SetLabel(isa ? isa : model::plant_batch_isa());
}
BENCHMARK(BM_PlantBatchRk4Step)->DenseRange(0, 3);

/// control::kNetLanes nn_velocity controllers run together (nn_velocity_batch.hpp): forward pass,
/// robust gain, tuning-law step and the law's torques; items = controller steps (robots).
/// Argument: the SimdLevel (1 = SSE2, 2 = AVX2, 3 = AVX-512F), compare BM_ControllerOnly.
void BM_NnVelocityBatch(benchmark::State& bench) {
  const auto level = static_cast<SimdLevel>(bench.range(0));
  if (!simd_supported(level)) {
    bench.SkipWithError("this CPU lacks the level");
    return;
  }
  control::NnVelocityBatch batch(10);
  std::vector<std::unique_ptr<control::DynamicController>> controllers;
  std::array<control::ControlInput, control::kNetLanes> in{};
  std::array<const control::ControlInput*, control::kNetLanes> inputs{};
  for (int lane = 0; lane < control::kNetLanes; ++lane) {
    controllers.push_back(control::make_controller(
        control::dynamic_controller_config("nn_velocity"), {}, static_cast<std::uint64_t>(lane)));
    batch.set_lane(lane, *controllers.back()->nn_velocity_law());
    control::ControlInput& c = in[static_cast<std::size_t>(lane)];
    c.state = model::RobotState{3.0, -0.8, 1.5, 0.4 + 0.01 * lane, 0.1};
    c.reference = circle(0.3);
    c.command = control::kinematic_command({}, 0.8, c.state, c.reference);
    inputs[static_cast<std::size_t>(lane)] = &c;
  }
  std::array<Vec2, control::kNetLanes> torques{};
  for (auto _ : bench) {
    batch.compute(inputs, torques, level);
    benchmark::DoNotOptimize(torques);
  }
  bench.SetItemsProcessed(bench.iterations() * control::kNetLanes);
  bench.SetLabel(std::string(to_string(level)));
}
BENCHMARK(BM_NnVelocityBatch)->DenseRange(1, 3);

}  // namespace
