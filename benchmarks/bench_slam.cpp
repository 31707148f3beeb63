// EKF-SLAM cost (target in docs/benchmarks.md: O(n^2) per observation, <= 0.2 ms per step at 100
// landmarks), and the PythonRobotics EKF-SLAM workload for comparison (its ekf_slam.py: DT = 0.1,
// v = 1 m/s, yaw rate 0.1 rad/s, MAX_RANGE = 20 m, every landmark visible; docs/benchmarks.md
// quotes 11 ms/step at 20 landmarks and 154 ms/step at 50 for it).
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "fleetform/common/rng.hpp"
#include "fleetform/slam/ekf_slam.hpp"
#include "fleetform/slam/models.hpp"
#include "fleetform/slam/sensors.hpp"

namespace {

using namespace fleetform;
using namespace fleetform::slam;

constexpr int kObservationsPerStep = 10;

// One step = predict + fuse kObservationsPerStep observations into a map of N landmarks, all
// already mapped (known association, so association cost does not hide the fusion cost).
void BM_SlamStep(benchmark::State& state) {
  const int n_landmarks = static_cast<int>(state.range(0));
  SlamConfig config;
  config.enabled = true;
  config.max_landmarks = n_landmarks;
  config.sensor.range = 1e9;
  Rng rng(1);
  const double side = std::sqrt(static_cast<double>(n_landmarks)) * 2.0;
  const std::vector<Vec2> landmarks =
      generate_landmarks(n_landmarks, Vec2(-side, -side), Vec2(side, side), 0.5, rng);
  const Vec3 pose(0.0, 0.0, 0.0);
  EkfSlam slam(config, 0.5, pose);
  std::vector<LandmarkObservation> all;
  all.reserve(landmarks.size());
  sense_landmarks(pose, landmarks, config.sensor, rng, all);
  slam.update(all);  // map everything
  if (slam.landmark_count() != n_landmarks) state.SkipWithError("not all landmarks mapped");
  // The scan: kObservationsPerStep observations spread over the map (every (N/k)-th landmark).
  std::vector<LandmarkObservation> scan;
  for (int i = 0; i < kObservationsPerStep; ++i) {
    scan.push_back(all[static_cast<std::size_t>(i * n_landmarks / kObservationsPerStep)]);
  }
  const OdometryReading still{0.0, 0.0};
  for (auto _ : state) {
    slam.predict(still, 0.1);
    const UpdateStats stats = slam.update(scan);
    benchmark::DoNotOptimize(stats);
    benchmark::ClobberMemory();
  }
  const double n = slam.state_size();
  state.counters["state_size"] = n;
  state.counters["obs_per_step"] = kObservationsPerStep;
  // CPU seconds per observation divided by n^2: flat across sizes when the cost is O(n^2).
  state.counters["s_per_obs_per_n2"] = benchmark::Counter(
      kObservationsPerStep * n * n,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_SlamStep)
    ->Arg(10)
    ->Arg(50)
    ->Arg(100)
    ->Arg(200)
    ->Arg(500)
    ->Unit(benchmark::kMicrosecond);

// PythonRobotics ekf_slam.py workload: per step simulate the truth and the sensors, predict, and
// fuse every landmark (all within MAX_RANGE = 20 m of the circle v = 1, w = 0.1 about (0, 10)).
// Their association is Mahalanobis nearest neighbour: arg 1 = 1 uses "nearest", 0 "known".
void BM_PythonRoboticsWorkload(benchmark::State& state) {
  const int n_landmarks = static_cast<int>(state.range(0));
  const bool nearest = state.range(1) != 0;
  SlamConfig config;
  config.enabled = true;
  config.association =
      nearest ? fleetform::slam::DataAssociation::nearest : fleetform::slam::DataAssociation::known;
  config.max_landmarks = n_landmarks;
  config.sensor.range = 20.0;
  config.odometry_noise = 0.05;
  Rng rng(2);
  const std::vector<Vec2> landmarks =
      generate_landmarks(n_landmarks, Vec2(-6.0, 4.0), Vec2(6.0, 16.0), 1.0, rng);
  const double dt = 0.1, v = 1.0, omega = 0.1;
  Vec3 truth(0.0, 0.0, 0.0);
  EkfSlam slam(config, 0.5, truth);
  std::vector<LandmarkObservation> scan;
  scan.reserve(landmarks.size());
  std::size_t observed = 0;
  auto step = [&]() {
    truth = motion_model(truth, v, omega, dt);
    truth(2) = wrap_angle(truth(2));
    const OdometryReading odo = measure_odometry(v, omega, 0.5, config, rng);
    sense_landmarks(truth, landmarks, config.sensor, rng, scan);
    observed += scan.size();
    slam.predict(odo, dt);
    return slam.update(scan);
  };
  for (int i = 0; i < 5; ++i) step();  // map every landmark first
  if (slam.landmark_count() != n_landmarks) state.SkipWithError("map incomplete");
  observed = 0;
  for (auto _ : state) {
    const UpdateStats stats = step();
    benchmark::DoNotOptimize(stats);
  }
  state.counters["obs_per_step"] =
      static_cast<double>(observed) / static_cast<double>(state.iterations());
  state.counters["map_size"] = slam.landmark_count();
}
BENCHMARK(BM_PythonRoboticsWorkload)
    ->Args({20, 1})
    ->Args({50, 1})
    ->Args({20, 0})
    ->Args({50, 0})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
