// The batched plant (plant_batch.hpp) against the scalar reference model::rk4_step, and the
// scalar step with shared disturbance sines against the plain one (bit for bit).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "fleetform/common/rng.hpp"
#include "fleetform/model/plant.hpp"
#include "fleetform/model/plant_batch.hpp"

namespace fm = fleetform::model;
using fleetform::Vec2;

namespace {

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

/// A random robot: every parameter of the plant varied, torques sometimes at the limit.
struct RandomRobot {
  fm::RobotParams params;
  fm::DisturbancePhases phases;
  fm::RobotState state;
  Vec2 torques;
};

RandomRobot random_robot(fleetform::Rng& rng) {
  RandomRobot r;
  fm::RobotParams& p = r.params;
  p.mass = rng.uniform(2.0, 40.0);
  p.inertia = rng.uniform(0.2, 10.0);
  p.wheel_radius = rng.uniform(0.03, 0.2);
  p.half_track = rng.uniform(0.1, 0.6);
  p.com_offset = rng.uniform(-0.2, 0.3);
  p.max_wheel_torque = rng.uniform(1.0, 60.0);
  p.friction.viscous = rng.uniform(0.0, 5.0);
  p.friction.coulomb = rng.uniform(0.0, 3.0);
  p.friction.coulomb_smoothing = rng.uniform(0.002, 0.2);
  if (rng.uniform() < 0.7) {
    p.disturbance.amplitude = rng.uniform(0.0, 3.0);
    p.disturbance.frequency = rng.uniform(0.0, 2.0);
  }
  if (rng.uniform() < 0.5) {
    p.payload.time = rng.uniform(0.0, 0.02);
    p.payload.mass = rng.uniform(-1.0, 10.0);
    p.payload.inertia = rng.uniform(-0.1, 2.0);
  }
  r.phases = fm::DisturbancePhases(rng.uniform(0.0, 6.3), rng.uniform(0.0, 6.3));
  // Headings well beyond one turn, speeds from standstill (tanh's steep part) to fast.
  const double speed_scale = rng.uniform() < 0.3 ? 0.01 : 2.0;
  r.state = fm::RobotState{rng.uniform(-50.0, 50.0), rng.uniform(-50.0, 50.0),
                           rng.uniform(-40.0, 40.0), rng.uniform(-speed_scale, speed_scale),
                           rng.uniform(-speed_scale, speed_scale)};
  const double limit = p.max_wheel_torque;
  Vec2 tau(rng.uniform(-2.0 * limit, 2.0 * limit), rng.uniform(-2.0 * limit, 2.0 * limit));
  r.torques = fm::saturate_torques(tau, limit);  // often at the limit
  return r;
}

/// |a - b| within `rel` of the component's size (with a floor for components near zero).
void expect_close(double batched, double scalar, double floor, double rel, const char* what) {
  EXPECT_LE(std::abs(batched - scalar), rel * std::max(std::abs(scalar), floor))
      << what << ": batched " << batched << " scalar " << scalar;
}

}  // namespace

TEST(PlantBatch, SharedDisturbanceSinesGiveTheScalarStepBitForBit) {
  fleetform::Rng rng(7);
  for (int k = 0; k < 2000; ++k) {
    const RandomRobot r = random_robot(rng);
    const double t = rng.uniform(0.0, 100.0), h = 1e-3;
    const fm::RobotState a = fm::rk4_step(r.params, r.phases, r.state, r.torques, t, h);
    const fm::DisturbanceTrig trig = fm::disturbance_trig(r.params.disturbance.frequency, t, h);
    const fm::RobotState b = fm::rk4_step(r.params, r.phases, r.state, r.torques, t, h, trig);
    ASSERT_TRUE(same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.theta, b.theta) &&
                same_bits(a.v, b.v) && same_bits(a.omega, b.omega))
        << "robot " << k;
  }
}

TEST(PlantBatch, SinCosAndTanhMatchTheCLibrary) {
  fleetform::Rng rng(11);
  std::vector<double> x;
  for (int k = 0; k < 20000; ++k) x.push_back(rng.uniform(-4.0, 4.0));
  for (int k = 0; k < 20000; ++k) x.push_back(rng.uniform(-1e5, 1e5));
  for (int k = 0; k < 2000; ++k) x.push_back(rng.uniform(-1e-6, 1e-6));
  for (int k = -8; k <= 8; ++k) x.push_back(k * fleetform::kPi / 4.0);  // quadrant boundaries
  const double inf = std::numeric_limits<double>::infinity();
  x.insert(x.end(), {0.0, -0.0, 1e-300, 21.99, 22.0, 23.0, -30.0, 1e6, -3e8, inf, -inf,
                     std::numeric_limits<double>::quiet_NaN()});
  std::vector<double> s(x.size()), c(x.size()), t(x.size());
  fm::batch_sin_cos(x, s, c);
  fm::batch_tanh(x, t);
  const double ulp = std::numeric_limits<double>::epsilon();
  for (std::size_t i = 0; i < x.size(); ++i) {
    SCOPED_TRACE(x[i]);
    if (!std::isfinite(x[i])) {
      EXPECT_TRUE(std::isnan(s[i]) && std::isnan(c[i]));
    } else {
      // sin and cos are bounded by 1: an absolute error of a few ulp of 1.
      EXPECT_LE(std::abs(s[i] - std::sin(x[i])), 2.0 * ulp);
      EXPECT_LE(std::abs(c[i] - std::cos(x[i])), 2.0 * ulp);
    }
    const double tr = std::tanh(x[i]);
    if (std::isnan(tr)) {
      EXPECT_TRUE(std::isnan(t[i]));
    } else {
      EXPECT_LE(std::abs(t[i] - tr), 4.0 * ulp * std::abs(tr));
      EXPECT_EQ(std::signbit(t[i]), std::signbit(tr));
    }
  }
}

TEST(PlantBatch, OneStepMatchesTheScalarStepToRoundOff) {
  fleetform::Rng rng(3);
  double worst = 0.0;
  for (int trial = 0; trial < 500; ++trial) {
    const int lanes = 1 + trial % fm::kPlantLanes;  // partly filled batches too
    const double t = rng.uniform(0.0, 0.03), h = trial % 2 ? 1e-3 : 1e-2;
    std::vector<RandomRobot> robots;
    std::vector<fm::DisturbanceTrig> trig(lanes);
    fm::PlantBatch batch;
    for (int lane = 0; lane < lanes; ++lane) {
      robots.push_back(random_robot(rng));
      const RandomRobot& r = robots.back();
      trig[lane] = fm::disturbance_trig(r.params.disturbance.frequency, t, h);
      batch.set_lane(lane, r.params, r.phases, r.state, r.torques, &trig[lane]);
    }
    fm::rk4_substeps(batch, t, h, 1);
    for (int lane = 0; lane < lanes; ++lane) {
      const RandomRobot& r = robots[lane];
      const fm::RobotState ref = fm::rk4_step(r.params, r.phases, r.state, r.torques, t, h);
      const fm::RobotState got = batch.state(lane);
      // Relative to the size of the component, or of the change it made for those near zero.
      expect_close(got.x, ref.x, 1e-3, 1e-12, "x");
      expect_close(got.y, ref.y, 1e-3, 1e-12, "y");
      expect_close(got.theta, ref.theta, 1e-3, 1e-12, "theta");
      expect_close(got.v, ref.v, 1e-3, 1e-12, "v");
      expect_close(got.omega, ref.omega, 1e-3, 1e-12, "omega");
      EXPECT_EQ(batch.v_sum[lane], got.v);
      EXPECT_EQ(batch.omega_sum[lane], got.omega);
      for (double d : {got.x - ref.x, got.y - ref.y, got.theta - ref.theta}) {
        worst = std::max(worst, std::abs(d) / 50.0);
      }
    }
  }
  RecordProperty("worst_relative_position_difference", std::to_string(worst));
}

TEST(PlantBatch, SubStepsMatchTheScalarLoopAndEveryInstructionSetGivesTheSameBits) {
  fleetform::Rng rng(5);
  const int substeps = 10;
  const double t0 = 0.37, h = 1e-3;
  std::vector<RandomRobot> robots;
  std::vector<std::vector<fm::DisturbanceTrig>> trig(fm::kPlantLanes);
  fm::PlantBatch batch;
  for (int lane = 0; lane < fm::kPlantLanes; ++lane) {
    robots.push_back(random_robot(rng));
    RandomRobot& r = robots.back();
    r.params.payload.time = lane % 2 ? t0 + 0.004 : -1.0;  // a payload step inside the period
    r.params.payload.mass = 3.0;
    for (int s = 0; s < substeps; ++s) {
      trig[lane].push_back(fm::disturbance_trig(r.params.disturbance.frequency, t0 + s * h, h));
    }
    batch.set_lane(lane, r.params, r.phases, r.state, r.torques, trig[lane].data());
  }
  const fm::PlantBatch start = batch;
  fm::rk4_substeps(batch, t0, h, substeps);
  std::vector<fm::PlantBatch> by_isa;
  const std::vector<std::string> isas = fm::plant_batch_isas();
  ASSERT_EQ(isas.front(), "sse2");
  for (const std::string& isa : isas) {
    by_isa.push_back(start);
    fm::rk4_substeps(by_isa.back(), t0, h, substeps, isa.c_str());
  }
  EXPECT_THROW(fm::rk4_substeps(by_isa.back(), t0, h, 1, "no-such-isa"), std::invalid_argument);
  for (int lane = 0; lane < fm::kPlantLanes; ++lane) {
    SCOPED_TRACE(lane);
    const RandomRobot& r = robots[lane];
    fm::RobotState ref = r.state;
    double v_sum = 0.0, w_sum = 0.0;
    for (int s = 0; s < substeps; ++s) {
      ref = fm::rk4_step(r.params, r.phases, ref, r.torques, t0 + s * h, h);
      v_sum += ref.v;
      w_sum += ref.omega;
    }
    const fm::RobotState got = batch.state(lane);
    expect_close(got.x, ref.x, 1e-3, 1e-12, "x");
    expect_close(got.y, ref.y, 1e-3, 1e-12, "y");
    expect_close(got.theta, ref.theta, 1e-3, 1e-12, "theta");
    expect_close(got.v, ref.v, 1e-3, 1e-12, "v");
    expect_close(got.omega, ref.omega, 1e-3, 1e-12, "omega");
    expect_close(batch.v_sum[lane], v_sum, 1e-3, 1e-12, "v_sum");
    expect_close(batch.omega_sum[lane], w_sum, 1e-3, 1e-12, "omega_sum");
    // Every instruction set the CPU has: no FMA contraction anywhere, so the very same bits.
    for (std::size_t k = 0; k < isas.size(); ++k) {
      const fm::RobotState other = by_isa[k].state(lane);
      EXPECT_TRUE(same_bits(got.x, other.x) && same_bits(got.y, other.y) &&
                  same_bits(got.theta, other.theta) && same_bits(got.v, other.v) &&
                  same_bits(got.omega, other.omega))
          << fm::plant_batch_isa() << " vs " << isas[k];
    }
  }
}

TEST(PlantBatch, NonFiniteLanesStayInTheirLane) {
  fleetform::Rng rng(9);
  fm::PlantBatch batch;
  std::vector<RandomRobot> robots;
  for (int lane = 0; lane < fm::kPlantLanes; ++lane) {
    robots.push_back(random_robot(rng));
    robots.back().params.disturbance.amplitude = 0.0;
    if (lane == 2) robots.back().state.theta = std::numeric_limits<double>::quiet_NaN();
    if (lane == 5) robots.back().state.v = std::numeric_limits<double>::infinity();
    const RandomRobot& r = robots.back();
    batch.set_lane(lane, r.params, r.phases, r.state, r.torques, nullptr);
  }
  fm::rk4_substeps(batch, 0.0, 1e-3, 3);
  for (int lane = 0; lane < fm::kPlantLanes; ++lane) {
    const bool finite = fm::is_finite(batch.state(lane));
    EXPECT_EQ(finite, lane != 2 && lane != 5) << lane;
  }
}
