// Sensors and configuration of the SLAM area: noise statistics, visibility, landmark generation,
// validation messages keyed by the YAML names.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "fleetform/slam/sensors.hpp"
#include "fleetform/slam/slam_config.hpp"

namespace fleetform::slam {
namespace {

bool has_key(const ConfigErrors& errors, const std::string& key) {
  return std::any_of(errors.begin(), errors.end(),
                     [&](const ConfigError& e) { return e.key == key; });
}

TEST(SlamConfig, DefaultsAreValid) {
  ConfigErrors errors;
  SlamConfig{}.validate(errors);
  EXPECT_TRUE(errors.empty());
}

TEST(SlamConfig, EveryProblemIsReportedWithItsYamlKey) {
  SlamConfig config;
  config.association = static_cast<DataAssociation>(7);  // not a listed value
  config.sensor.range = -1.0;
  config.sensor.fov_deg = 400.0;
  config.sensor.range_noise = 0.0;
  config.sensor.bearing_noise_deg = NAN;
  config.sensor.rate = 0.0;
  config.odometry_noise = -0.1;
  config.odometry_noise_floor = -1.0;
  config.odometry_correlation_s = -1.0;
  config.jcbb.merge_chi2 = NAN;
  config.gate_chi2 = 30.0;
  config.new_landmark_chi2 = 20.0;  // below the gate
  config.initial_position_std = -1.0;
  config.initial_heading_std_deg = -1.0;
  config.max_landmarks = -3;
  ConfigErrors errors;
  config.validate(errors);
  for (const char* key :
       {"association", "sensor.range", "sensor.fov_deg", "sensor.range_noise",
        "sensor.bearing_noise_deg", "sensor.rate", "odometry_noise", "odometry_noise_floor",
        "odometry_correlation_s", "jcbb.merge_chi2", "new_landmark_chi2", "initial_position_std",
        "initial_heading_std_deg", "max_landmarks"}) {
    EXPECT_TRUE(has_key(errors, key)) << key;
  }
  EXPECT_EQ(errors.size(), 14u);
}

TEST(Odometry, WheelNoiseHasTheConfiguredStatistics) {
  // u_meas = u (1 + s N) + f N' per wheel: mean u, variance (s u)^2 + f^2, wheels independent.
  SlamConfig config;
  config.odometry_noise = 0.05;
  config.odometry_noise_floor = 0.002;
  const double R = 0.5, v = 0.4, omega = 0.3;
  const double ur = v + R * omega, ul = v - R * omega;
  Rng rng(17);
  const int n = 200000;
  double sum_r = 0, sum_l = 0, sq_r = 0, sq_l = 0, cross = 0;
  for (int i = 0; i < n; ++i) {
    const OdometryReading odo = measure_odometry(v, omega, R, config, rng);
    const double mr = odo.v + R * odo.omega - ur;
    const double ml = odo.v - R * odo.omega - ul;
    sum_r += mr;
    sum_l += ml;
    sq_r += mr * mr;
    sq_l += ml * ml;
    cross += mr * ml;
  }
  const double var_r = 0.05 * 0.05 * ur * ur + 0.002 * 0.002;
  const double var_l = 0.05 * 0.05 * ul * ul + 0.002 * 0.002;
  // 5 standard errors of the sample mean / variance (var of s^2 ~ 2 var^2 / n).
  EXPECT_NEAR(sum_r / n, 0.0, 5.0 * std::sqrt(var_r / n));
  EXPECT_NEAR(sum_l / n, 0.0, 5.0 * std::sqrt(var_l / n));
  EXPECT_NEAR(sq_r / n, var_r, 5.0 * var_r * std::sqrt(2.0 / n));
  EXPECT_NEAR(sq_l / n, var_l, 5.0 * var_l * std::sqrt(2.0 / n));
  EXPECT_NEAR(cross / n, 0.0, 5.0 * std::sqrt(var_r * var_l / n));
}

TEST(Odometry, NoiseFreeIsExactAndStandingStillOnlyShowsTheFloor) {
  SlamConfig config;
  config.odometry_noise = 0.0;
  config.odometry_noise_floor = 0.0;
  Rng rng(1);
  const OdometryReading odo = measure_odometry(0.3, -0.2, 0.5, config, rng);
  EXPECT_DOUBLE_EQ(odo.v, 0.3);
  EXPECT_DOUBLE_EQ(odo.omega, -0.2);
  config.odometry_noise = 0.05;
  const OdometryReading still = measure_odometry(0.0, 0.0, 0.5, config, rng);
  EXPECT_EQ(still.v, 0.0);  // relative noise of a standing wheel is zero
  EXPECT_EQ(still.omega, 0.0);
}

TEST(RangeBearingSensor, RangeAndFieldOfViewLimitVisibility) {
  RangeBearingSensorConfig sensor;
  sensor.range = 5.0;
  sensor.fov_deg = 90.0;  // +-45 deg about the heading
  sensor.range_noise = 1e-9;
  sensor.bearing_noise_deg = 1e-9;
  const Vec3 pose(1.0, 1.0, kPi / 2);  // facing +y
  const std::vector<Vec2> landmarks = {
      {1.0, 4.0},   // ahead, 3 m: seen, bearing 0
      {1.0, 7.0},   // ahead, 6 m: too far
      {3.0, 3.0},   // 45 deg right at 2.83 m: on the edge (-45 deg), seen
      {4.0, 2.0},   // ~71.6 deg right: outside the field of view
      {1.0, -1.0},  // behind
      {0.0, 3.0}};  // 26.6 deg left: seen
  Rng rng(2);
  std::vector<LandmarkObservation> out;
  out.reserve(landmarks.size());
  sense_landmarks(pose, landmarks, sensor, rng, out);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].true_id, 0);
  EXPECT_NEAR(out[0].range_m, 3.0, 1e-6);
  EXPECT_NEAR(out[0].bearing_rad, 0.0, 1e-6);
  EXPECT_EQ(out[1].true_id, 2);
  EXPECT_NEAR(out[1].bearing_rad, -kPi / 4, 1e-6);
  EXPECT_EQ(out[2].true_id, 5);
  EXPECT_NEAR(out[2].bearing_rad, std::atan2(1.0, 2.0), 1e-6);
  sensor.fov_deg = 360.0;
  sense_landmarks(pose, landmarks, sensor, rng, out);
  EXPECT_EQ(out.size(), 5u);  // all but the far one
}

TEST(RangeBearingSensor, NoiseHasTheConfiguredStd) {
  RangeBearingSensorConfig sensor;
  sensor.range_noise = 0.05;
  sensor.bearing_noise_deg = 1.0;
  const Vec3 pose(0.0, 0.0, 0.0);
  const std::vector<Vec2> landmarks = {{2.0, 0.0}};
  Rng rng(4);
  std::vector<LandmarkObservation> out;
  out.reserve(1);
  const int n = 100000;
  double sr = 0.0, sb = 0.0;
  for (int i = 0; i < n; ++i) {
    sense_landmarks(pose, landmarks, sensor, rng, out);
    sr += (out[0].range_m - 2.0) * (out[0].range_m - 2.0);
    sb += out[0].bearing_rad * out[0].bearing_rad;
  }
  const double b = kPi / 180.0;
  EXPECT_NEAR(std::sqrt(sr / n), 0.05, 0.05 * 5.0 / std::sqrt(2.0 * n));
  EXPECT_NEAR(std::sqrt(sb / n), b, b * 5.0 / std::sqrt(2.0 * n));
}

TEST(Landmarks, GeneratedInsideTheRectangleWithMinimumSeparationAndSeeded) {
  Rng rng(8);
  const std::vector<Vec2> lm = generate_landmarks(40, Vec2(-5.0, 0.0), Vec2(5.0, 8.0), 1.0, rng);
  ASSERT_EQ(lm.size(), 40u);
  for (std::size_t i = 0; i < lm.size(); ++i) {
    EXPECT_GE(lm[i](0), -5.0);
    EXPECT_LT(lm[i](0), 5.0);
    EXPECT_GE(lm[i](1), 0.0);
    EXPECT_LT(lm[i](1), 8.0);
    for (std::size_t j = 0; j < i; ++j) EXPECT_GE((lm[i] - lm[j]).norm(), 1.0);
  }
  Rng again(8);
  EXPECT_EQ(generate_landmarks(40, Vec2(-5.0, 0.0), Vec2(5.0, 8.0), 1.0, again), lm);
  // A 1 m square cannot hold 10 points 2 m apart: only one fits.
  Rng tight(8);
  EXPECT_EQ(generate_landmarks(10, Vec2(0.0, 0.0), Vec2(1.0, 1.0), 2.0, tight).size(), 1u);
}

}  // namespace
}  // namespace fleetform::slam
