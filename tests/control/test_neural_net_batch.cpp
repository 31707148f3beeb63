// The batched two-layer network and nn_velocity law (neural_net_batch.hpp, nn_velocity_batch.hpp)
// against the per-robot reference (TwoLayerNet, NnVelocityController) over many random states
// and steps, idle lanes, every instruction set, and the preconditions.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <vector>

#include "fleetform/common/rng.hpp"
#include "fleetform/control/dynamic_controller.hpp"
#include "fleetform/control/neural_net_batch.hpp"
#include "fleetform/control/nn_velocity_batch.hpp"

namespace fleetform::control {
namespace {

constexpr double kRel = 1e-12;

/// |got - want| within kRel of max(|want|, scale): relative, with a floor at the quantity's scale.
void expect_close(double got, double want, double scale, const char* what, int lane, int step) {
  EXPECT_LE(std::abs(got - want), kRel * std::max(std::abs(want), scale))
      << what << " lane " << lane << " step " << step << ": batched " << got << " reference "
      << want;
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

/// A network per lane with different gains (K_Z > 0 in some, so that the robust term counts),
/// V_0 spread widely (some hidden units saturated) and W grown by a few reference steps.
std::vector<TwoLayerNet> random_nets(Rng& rng, int inputs, int hidden) {
  std::vector<TwoLayerNet> nets;
  for (int l = 0; l < kNetLanes; ++l) {
    NeuralNetConfig c;
    c.hidden = hidden;
    c.f_gain = rng.uniform(10.0, 2000.0);
    c.g_gain = rng.uniform(1.0, 50.0);
    c.kappa = rng.uniform(0.0, 0.1);
    c.kz = l % 2 == 0 ? 0.0 : rng.uniform(0.0, 5.0);
    c.zb = rng.uniform(0.0, 20.0);
    c.initial_v_range = l == 7 ? 200.0 : rng.uniform(0.1, 3.0);  // lane 7: |z| up to ~1000
    nets.emplace_back(c, inputs, 2, 1000 + static_cast<std::uint64_t>(l));
    Eigen::VectorXd x(inputs), s(2);
    for (int k = 0; k < 3; ++k) {
      for (int i = 0; i < inputs; ++i) x(i) = rng.uniform(-2.0, 2.0);
      s << rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0);
      nets.back().evaluate(x);
      nets.back().update(s, 0.01);
    }
  }
  return nets;
}

TEST(TwoLayerNetBatch, AgreesWithTheReferenceToRoundOffOverManyRandomStatesAndSteps) {
  Rng rng(11);
  for (const int hidden : {10, 3, 17}) {
    const int inputs = 6;
    std::vector<TwoLayerNet> nets = random_nets(rng, inputs, hidden);
    TwoLayerNetBatch batch(inputs, hidden, 2);
    for (int l = 0; l < kNetLanes; ++l) batch.set_lane(l, nets[static_cast<std::size_t>(l)]);
    for (int step = 0; step < 300; ++step) {
      // Every 50 steps the reference restarts from the batch's weights: one-step agreement from
      // many weights, and free-running agreement over 50 steps in between.
      if (step % 50 == 0) {
        for (int l = 0; l < kNetLanes; ++l) batch.get_lane(l, nets[static_cast<std::size_t>(l)]);
      }
      std::vector<double> robust(kNetLanes);
      std::vector<Eigen::VectorXd> f_ref;
      for (int l = 0; l < kNetLanes; ++l) {
        Eigen::VectorXd x(inputs), s(2);
        const double size = rng.uniform() < 0.2 ? 20.0 : 1.0;
        for (int i = 0; i < inputs; ++i) batch.x(i)[l] = x(i) = rng.uniform(-size, size);
        for (int j = 0; j < 2; ++j) batch.s(j)[l] = s(j) = rng.uniform(-0.5, 0.5);
        batch.dt_s[l] = 0.01;
        batch.active[l] = 1.0;
        TwoLayerNet& net = nets[static_cast<std::size_t>(l)];
        f_ref.push_back(net.evaluate(x));
        robust[static_cast<std::size_t>(l)] = net.robust_gain();
        net.update(s, 0.01);
      }
      batch.step();
      for (int l = 0; l < kNetLanes; ++l) {
        const TwoLayerNet& net = nets[static_cast<std::size_t>(l)];
        const double f_scale = 1.0 + net.w().cwiseAbs().maxCoeff();
        for (int j = 0; j < 2; ++j) {
          expect_close(batch.f_hat(j)[l], f_ref[static_cast<std::size_t>(l)](j), f_scale, "f_hat",
                       l, step);
        }
        expect_close(batch.robust_gain()[l], robust[static_cast<std::size_t>(l)], 1.0, "robust", l,
                     step);
        TwoLayerNet got = net;
        batch.get_lane(l, got);
        const double w_scale = net.w().cwiseAbs().maxCoeff() + 1e-3;
        const double v_scale = net.v().cwiseAbs().maxCoeff();
        for (Eigen::Index e = 0; e < net.w().size(); ++e) {
          expect_close(got.w().data()[e], net.w().data()[e], w_scale, "W", l, step);
        }
        for (Eigen::Index e = 0; e < net.v().size(); ++e) {
          expect_close(got.v().data()[e], net.v().data()[e], v_scale, "V", l, step);
        }
        expect_close(batch.w_norm(l), net.w().norm(), w_scale, "||W||", l, step);
        expect_close(batch.v_norm(l), net.v().norm(), v_scale, "||V||", l, step);
      }
      if (::testing::Test::HasFailure()) return;
    }
  }
}

TEST(TwoLayerNetBatch, IdleLanesKeepTheirWeightsBitForBit) {
  Rng rng(3);
  std::vector<TwoLayerNet> nets = random_nets(rng, 4, 5);
  TwoLayerNetBatch batch(4, 5, 2);
  for (int l = 0; l < kNetLanes; ++l) batch.set_lane(l, nets[static_cast<std::size_t>(l)]);
  for (int l = 0; l < kNetLanes; ++l) {
    for (int i = 0; i < 4; ++i) batch.x(i)[l] = rng.uniform(-1.0, 1.0);
    batch.s(0)[l] = batch.s(1)[l] = 0.3;
    batch.dt_s[l] = 0.01;
    batch.active[l] = l % 3 == 0 ? 0.0 : 1.0;
  }
  batch.step();
  for (int l = 0; l < kNetLanes; ++l) {
    TwoLayerNet got = nets[static_cast<std::size_t>(l)];
    batch.get_lane(l, got);
    const TwoLayerNet& before = nets[static_cast<std::size_t>(l)];
    bool same = true;
    for (Eigen::Index e = 0; e < got.v().size(); ++e)
      same = same && same_bits(got.v().data()[e], before.v().data()[e]);
    for (Eigen::Index e = 0; e < got.w().size(); ++e)
      same = same && same_bits(got.w().data()[e], before.w().data()[e]);
    EXPECT_EQ(same, l % 3 == 0) << "lane " << l;  // the active lanes did learn
  }
}

TEST(TwoLayerNetBatch, EveryInstructionSetGivesTheSameBits) {
  Rng rng(5);
  const std::vector<TwoLayerNet> nets = random_nets(rng, 6, 10);
  std::vector<double> inputs(6 * kNetLanes), errors(2 * kNetLanes);
  for (double& x : inputs) x = rng.uniform(-3.0, 3.0);
  for (double& s : errors) s = rng.uniform(-1.0, 1.0);
  std::vector<double> first;
  for (const SimdLevel level : supported_simd_levels()) {
    TwoLayerNetBatch batch(6, 10, 2);
    for (int l = 0; l < kNetLanes; ++l) batch.set_lane(l, nets[static_cast<std::size_t>(l)]);
    std::vector<double> out;
    for (int step = 0; step < 20; ++step) {
      for (int l = 0; l < kNetLanes; ++l) {
        for (int i = 0; i < 6; ++i) batch.x(i)[l] = inputs[static_cast<std::size_t>(i * 8 + l)];
        for (int j = 0; j < 2; ++j) batch.s(j)[l] = errors[static_cast<std::size_t>(j * 8 + l)];
        batch.dt_s[l] = 0.01;
        batch.active[l] = 1.0;
      }
      batch.step(level);
      for (int l = 0; l < kNetLanes; ++l) {
        out.push_back(batch.f_hat(0)[l]);
        out.push_back(batch.f_hat(1)[l]);
        out.push_back(batch.robust_gain()[l]);
        out.push_back(batch.w_norm(l));
        out.push_back(batch.v_norm(l));
      }
    }
    if (first.empty()) {
      first = out;
      continue;
    }
    ASSERT_EQ(out.size(), first.size());
    for (std::size_t e = 0; e < out.size(); ++e) {
      ASSERT_TRUE(same_bits(out[e], first[e])) << to_string(level) << " entry " << e;
    }
  }
}

TEST(TwoLayerNetBatch, RefusesWrongShapesAndLanes) {
  EXPECT_THROW(TwoLayerNetBatch(6, 0, 2), std::invalid_argument);
  EXPECT_THROW(TwoLayerNetBatch(-1, 3, 2), std::invalid_argument);
  TwoLayerNetBatch batch(6, 10, 2);
  NeuralNetConfig c;
  c.hidden = 9;
  const TwoLayerNet other(c, 6, 2, 1);
  EXPECT_THROW(batch.set_lane(0, other), std::invalid_argument);
  c.hidden = 10;
  const TwoLayerNet fits(c, 6, 2, 1);
  EXPECT_THROW(batch.set_lane(8, fits), std::invalid_argument);
  EXPECT_THROW(batch.set_lane(-1, fits), std::invalid_argument);
  EXPECT_NO_THROW(batch.set_lane(7, fits));
}

// ---- the nn_velocity law --------------------------------------------------------------------

std::unique_ptr<DynamicController> random_nn_velocity(Rng& rng, std::uint64_t seed) {
  DynamicControllerConfig config = dynamic_controller_config("nn_velocity");
  config.params["k4"] = vec2_value(rng.uniform(10.0, 200.0), rng.uniform(10.0, 100.0));
  config.params["network"]["f_gain"] = rng.uniform(50.0, 1000.0);
  config.params["network"]["kz"] = rng.uniform() < 0.5 ? 0.0 : rng.uniform(0.0, 2.0);
  ControllerModel model;
  model.wheel_radius = rng.uniform(0.03, 0.2);
  model.half_track = rng.uniform(0.1, 0.6);
  return make_controller(config, model, seed);
}

TEST(NnVelocityBatch, GivesTheTorquesOfEachRobotsOwnControllerToRoundOff) {
  Rng rng(21);
  std::vector<std::unique_ptr<DynamicController>> reference;
  NnVelocityBatch batch(10);
  for (int l = 0; l < kNetLanes; ++l) {
    reference.push_back(random_nn_velocity(rng, 77 + static_cast<std::uint64_t>(l)));
    const auto law = reference.back()->nn_velocity_law();
    ASSERT_TRUE(law && batch.fits(*law));
    batch.set_lane(l, *law);
  }
  for (int step = 0; step < 200; ++step) {
    std::array<ControlInput, kNetLanes> in{};
    std::array<const ControlInput*, kNetLanes> inputs{};
    for (int l = 0; l < kNetLanes; ++l) {
      ControlInput& c = in[static_cast<std::size_t>(l)];
      c.dt_s = 0.01;
      c.state.v = rng.uniform(-1.0, 1.0);
      c.state.omega = rng.uniform(-1.0, 1.0);
      c.command.velocity = Vec2(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
      c.command.acceleration = Vec2(rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0));
      // Lane 3 sits out one step in five: its controller is not called either.
      if (l != 3 || step % 5 != 0) inputs[static_cast<std::size_t>(l)] = &c;
    }
    std::array<Vec2, kNetLanes> torques{};
    batch.compute(inputs, torques);
    for (int l = 0; l < kNetLanes; ++l) {
      if (!inputs[static_cast<std::size_t>(l)]) continue;
      const Vec2 want = reference[static_cast<std::size_t>(l)]
                            ->compute(in[static_cast<std::size_t>(l)])
                            .wheel_torques;
      const double scale = 1.0 + want.norm();
      expect_close(torques[static_cast<std::size_t>(l)].x(), want.x(), scale, "tau_R", l, step);
      expect_close(torques[static_cast<std::size_t>(l)].y(), want.y(), scale, "tau_L", l, step);
      const WeightNorms got = batch.weight_norms(l);
      const WeightNorms ref = *reference[static_cast<std::size_t>(l)]->weight_norms();
      expect_close(got.w, ref.w, 1.0, "||W||", l, step);
      expect_close(got.v, ref.v, 1.0, "||V||", l, step);
    }
    if (::testing::Test::HasFailure()) return;
  }
}

TEST(NnVelocityBatch, OnlyNnVelocityControllersHandOverTheirLaw) {
  EXPECT_FALSE(make_controller(dynamic_controller_config("pd"), {}, 1)->nn_velocity_law());
  EXPECT_FALSE(make_controller(dynamic_controller_config("nn_point"), {}, 1)->nn_velocity_law());
  const auto nn = make_controller(dynamic_controller_config("nn_velocity"), {}, 1);
  ASSERT_TRUE(nn->nn_velocity_law());
  EXPECT_EQ(nn->nn_velocity_law()->net->hidden(), 10);
}

TEST(NnVelocityBatch, RefusesAnInputForAnEmptyLaneAndALawThatDoesNotFit) {
  NnVelocityBatch batch(10);
  ControlInput in;
  std::array<const ControlInput*, kNetLanes> inputs{};
  inputs[2] = &in;
  std::array<Vec2, kNetLanes> torques{};
  EXPECT_THROW(batch.compute(inputs, torques), std::invalid_argument);
  DynamicControllerConfig config = dynamic_controller_config("nn_velocity");
  config.params["network"]["hidden"] = 4;
  const auto small = make_controller(config, {}, 1);
  EXPECT_FALSE(batch.fits(*small->nn_velocity_law()));
  EXPECT_THROW(batch.set_lane(0, *small->nn_velocity_law()), std::invalid_argument);
  EXPECT_THROW(batch.set_lane(0, NnVelocityLaw{}), std::invalid_argument);
}

}  // namespace
}  // namespace fleetform::control
