// Closed-loop checks of the control area on the true plant (RK4 1 ms, control 10 ms, saturated
// torques) tracking a 3 m circle at 0.5 m/s (a 37.7 s lap); two laps, the second one measured.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "control/closed_loop.hpp"

namespace fleetform::control {
namespace {
using testing::ClosedLoopResult;
using testing::ClosedLoopSetup;
using testing::run_closed_loop;

/// The test conditions of docs/design.md §3.4: friction 2 v + 1 tanh(v / 0.01) on both channels
/// and a 1 N / 1 N m, 0.5 Hz sinusoidal disturbance.
ClosedLoopSetup disturbed_setup(const std::string& type) {
  ClosedLoopSetup setup;
  setup.plant.friction = {2.0, 1.0, 0.01};
  setup.plant.disturbance = {1.0, 0.5};
  setup.controller = dynamic_controller_config(type);
  setup.model.nominal = setup.plant;  // computed_torque knows friction, not the disturbance
  return setup;
}

struct CleanCase {
  std::string law;
  std::string controller;
};

class CleanConvergence : public ::testing::TestWithParam<CleanCase> {};

// Without friction, disturbance and com offset, steady tracking of the circle needs constant
// (v, w) and zero torque, so every law/controller pair has a zero-error equilibrium; starting
// 0.36 m off at rest, the outer loop (time constant 1/K_p = 1 s) and the inner loop (0.1 s) decay
// by e^-37 within the first lap. What remains is the 10 ms sample-and-hold and (for the NN) the
// residual of learning transients: far below 1 mm.
TEST_P(CleanConvergence, LastLapErrorBelowOneMillimetre) {
  ClosedLoopSetup setup;
  setup.law.type = enum_from_string<KinematicLawType>(GetParam().law);
  setup.controller = dynamic_controller_config(GetParam().controller);
  setup.model.nominal = setup.plant;
  setup.measure_axle = GetParam().law == "backstepping";  // backstepping tracks the axle
  const ClosedLoopResult result = run_closed_loop(setup);
  ASSERT_TRUE(result.finite);
  EXPECT_LT(result.last_lap_rms_m, 1e-3);
  EXPECT_LT(result.last_lap_max_m, 2e-3);
}

INSTANTIATE_TEST_SUITE_P(
    AllControllers, CleanConvergence,
    ::testing::Values(CleanCase{"lookahead", "kinematic"}, CleanCase{"lookahead", "pd"},
                      CleanCase{"lookahead", "computed_torque"},
                      CleanCase{"lookahead", "nn_velocity"}, CleanCase{"lookahead", "nn_point"},
                      CleanCase{"backstepping", "pd"}, CleanCase{"backstepping", "nn_velocity"}),
    [](const ::testing::TestParamInfo<CleanCase>& info) {
      return info.param.law + "_" + info.param.controller;
    });

// pd has no integral action: in steady state on the circle e_c = K4^-1 F(v, w) exactly, so the
// point velocity lags by J e_c and the look-ahead law settles at |p_d - P| = |J e_c| / K_p. The
// 0.5 Hz disturbance adds a small ripple; the RMS must match the prediction to within 10 %.
TEST(ClosedLoop, PdErrorMatchesSteadyStateFrictionLag) {
  const ClosedLoopSetup setup = disturbed_setup("pd");
  const double d = setup.plant.lookahead, radius = setup.circle.radius_m;
  const double w = setup.circle.rate();
  const double v = w * std::sqrt(radius * radius - d * d);  // axle speed on its inner circle
  const Vec2 e_c(
      model::friction(setup.plant.friction, v) / vec2_param(setup.controller.params, "k4").x(),
      model::friction(setup.plant.friction, w) / vec2_param(setup.controller.params, "k4").y());
  const double predicted = Vec2(e_c.x(), d * e_c.y()).norm() / setup.law.kp;  // |J e_c| / K_p
  const ClosedLoopResult result = run_closed_loop(setup);
  ASSERT_TRUE(result.finite);
  std::printf("pd last-lap RMS %.3f cm (steady-state prediction %.3f cm)\n",
              100 * result.last_lap_rms_m, 100 * predicted);
  EXPECT_NEAR(result.last_lap_rms_m, predicted, 0.1 * predicted);
}

// The networks learn friction and (partly) the disturbance online. A reference implementation saw
// 3.5 cm (pd) vs 0.20 / 0.14 cm (nn_velocity / nn_point); here 2.9 cm vs 0.13 / 0.16 cm, stable
// within 0.12-0.17 cm over NN seeds 1-6. Require a 10x improvement over pd (docs/design.md §3.4).
TEST(ClosedLoop, NeuralControllersTrackFarBetterThanPdUnderFrictionAndDisturbance) {
  const double pd = run_closed_loop(disturbed_setup("pd")).last_lap_rms_m;
  for (const std::string type : {"nn_velocity", "nn_point"}) {
    for (std::uint64_t seed : {1u, 7u}) {
      const ClosedLoopResult nn = run_closed_loop(disturbed_setup(type), seed);
      ASSERT_TRUE(nn.finite) << type;
      std::printf("%s (seed %d) last-lap RMS %.3f cm vs pd %.3f cm, |W| %.2f |V| %.2f\n",
                  type.c_str(), static_cast<int>(seed), 100 * nn.last_lap_rms_m, 100 * pd,
                  nn.weight_norms.w, nn.weight_norms.v);
      EXPECT_LT(10.0 * nn.last_lap_rms_m, pd) << type;
      // The weights stay bounded (e-modification) and have actually moved away from W_0 = 0.
      EXPECT_GT(nn.weight_norms.w, 0.1) << type;
      EXPECT_LT(nn.weight_norms.w, 100.0) << type;
    }
  }
}

// The oracle with a 50 % nominal-mass error still knows the friction, so it beats pd, but it
// cannot learn the disturbance nor correct its model: both networks do better.
TEST(ClosedLoop, ComputedTorqueWithMassErrorBetweenPdAndNetworks) {
  const double pd = run_closed_loop(disturbed_setup("pd")).last_lap_rms_m;
  ClosedLoopSetup exact = disturbed_setup("computed_torque");
  const double ct_exact = run_closed_loop(exact).last_lap_rms_m;
  for (double factor : {0.5, 1.5}) {
    ClosedLoopSetup wrong = disturbed_setup("computed_torque");
    wrong.model.nominal.mass *= factor;
    const ClosedLoopResult ct = run_closed_loop(wrong);
    ASSERT_TRUE(ct.finite);
    std::printf("computed_torque nominal mass x%.1f: %.3f cm (exact model %.3f cm)\n", factor,
                100 * ct.last_lap_rms_m, 100 * ct_exact);
    EXPECT_LT(3.0 * ct.last_lap_rms_m, pd);
    for (const std::string type : {"nn_velocity", "nn_point"}) {
      EXPECT_LT(run_closed_loop(disturbed_setup(type)).last_lap_rms_m, ct.last_lap_rms_m) << type;
    }
  }
}

// Backstepping + pd under friction: the same friction lag appears on the axle; the NN removes it.
TEST(ClosedLoop, BacksteppingWithNetworkBeatsBacksteppingWithPd) {
  ClosedLoopSetup setup = disturbed_setup("pd");
  setup.law.type = KinematicLawType::backstepping;
  setup.measure_axle = true;
  const double pd = run_closed_loop(setup).last_lap_rms_m;
  setup.controller = dynamic_controller_config("nn_velocity");
  const ClosedLoopResult nn = run_closed_loop(setup);
  ASSERT_TRUE(nn.finite);
  std::printf("backstepping axle RMS: pd %.3f cm, nn_velocity %.3f cm\n", 100 * pd,
              100 * nn.last_lap_rms_m);
  EXPECT_LT(10.0 * nn.last_lap_rms_m, pd);
}

// Deterministic: the same seed gives bit-identical trajectories; another seed another V_0.
TEST(ClosedLoop, DeterministicForAGivenSeed) {
  const ClosedLoopSetup setup = disturbed_setup("nn_velocity");
  EXPECT_EQ(run_closed_loop(setup, 3).last_lap_rms_m, run_closed_loop(setup, 3).last_lap_rms_m);
  EXPECT_NE(run_closed_loop(setup, 3).last_lap_rms_m, run_closed_loop(setup, 4).last_lap_rms_m);
}

}  // namespace
}  // namespace fleetform::control
