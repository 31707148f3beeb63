// Two-layer NN (Lewis, Jagannathan & Yesildirek 1998) with bias units: forward pass, one Euler
// step of the tuning laws against a hand computation, robust term, seeding, validation.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "fleetform/control/neural_net.hpp"

namespace fleetform::control {
namespace {

double sigmoid(double z) {
  return 1.0 / (1.0 + std::exp(-z));
}

TEST(TwoLayerNet, StartsWithZeroOutputWeightsAndSeededHiddenWeights) {
  NeuralNetConfig config;  // 10 hidden, V_0 ~ U(-1, 1)
  TwoLayerNet a(config, 6, 2, 42), b(config, 6, 2, 42), c(config, 6, 2, 43);
  EXPECT_EQ(a.w().rows(), 11);
  EXPECT_EQ(a.w().cols(), 2);
  EXPECT_EQ(a.v().rows(), 7);
  EXPECT_EQ(a.v().cols(), 10);
  EXPECT_EQ(a.w().norm(), 0.0);
  EXPECT_TRUE(a.v() == b.v());
  EXPECT_FALSE(a.v() == c.v());
  EXPECT_LE(a.v().cwiseAbs().maxCoeff(), 1.0);
  EXPECT_GT(a.v().cwiseAbs().maxCoeff(), 0.5);  // 70 draws from U(-1, 1)
  Eigen::VectorXd x = Eigen::VectorXd::Ones(6);
  EXPECT_EQ(a.evaluate(x).norm(), 0.0);
}

TEST(TwoLayerNet, ForwardPassHasBiasUnitsInBothLayers) {
  NeuralNetConfig config;
  config.hidden = 2;
  TwoLayerNet net(config, 2, 2, 1);
  net.v() << 0.1, -0.2,  // bias row
      0.3, 0.4,          // x1
      -0.5, 0.6;         // x2
  net.w() << 1.0, -1.0,  // bias row
      2.0, 0.5,          // hidden 1
      -1.5, 3.0;         // hidden 2
  Eigen::VectorXd x(2);
  x << 0.7, -1.2;
  const double s1 = sigmoid(0.1 + 0.3 * 0.7 - 0.5 * -1.2);
  const double s2 = sigmoid(-0.2 + 0.4 * 0.7 + 0.6 * -1.2);
  const Eigen::VectorXd& f = net.evaluate(x);
  EXPECT_NEAR(f(0), 1.0 + 2.0 * s1 - 1.5 * s2, 1e-14);
  EXPECT_NEAR(f(1), -1.0 + 0.5 * s1 + 3.0 * s2, 1e-14);
}

TEST(TwoLayerNet, TuningStepFromZeroWeightsHandComputed) {
  // V = 0: sigma = (0.5, 0.5), V^T x = 0, so W' = F dt (sigma_aug s^T) and, since W = 0, V' = 0.
  // F = 200, dt = 0.01, s = (1, 0): W'(:, 0) = 2 * (1, 0.5, 0.5), W'(:, 1) = 0.
  NeuralNetConfig config;
  config.hidden = 2;
  config.initial_v_range = 0.0;
  TwoLayerNet net(config, 2, 2, 1);
  Eigen::VectorXd x(2), s(2);
  x << 1.0, 2.0;
  s << 1.0, 0.0;
  net.evaluate(x);
  net.update(s, 0.01);
  EXPECT_NEAR(net.w()(0, 0), 2.0, 1e-14);
  EXPECT_NEAR(net.w()(1, 0), 1.0, 1e-14);
  EXPECT_NEAR(net.w()(2, 0), 1.0, 1e-14);
  EXPECT_EQ(net.w().col(1).norm(), 0.0);
  EXPECT_EQ(net.v().norm(), 0.0);
  // Next output: 2 + 0.5 + 0.5 = 3 in the direction of s.
  const Eigen::VectorXd& f = net.evaluate(x);
  EXPECT_NEAR(f(0), 3.0, 1e-14);
  EXPECT_NEAR(f(1), 0.0, 1e-14);
}

TEST(TwoLayerNet, TuningStepGeneralCaseHandComputed) {
  NeuralNetConfig config;
  config.hidden = 2;
  config.f_gain = 50.0;
  config.g_gain = 8.0;
  config.kappa = 0.3;
  TwoLayerNet net(config, 2, 2, 1);
  double V[3][2] = {{0.1, -0.2}, {0.3, 0.4}, {-0.5, 0.6}};
  double W[3][2] = {{1.0, -1.0}, {2.0, 0.5}, {-1.5, 3.0}};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 2; ++j) {
      net.v()(i, j) = V[i][j];
      net.w()(i, j) = W[i][j];
    }
  }
  const double xa[3] = {1.0, 0.7, -1.2};  // [bias, x]
  const double s[2] = {0.4, -0.3};
  const double dt = 0.01;
  const double s_norm = std::sqrt(0.4 * 0.4 + 0.3 * 0.3);  // 0.5

  // Hand computation, entry by entry (Lewis et al. 1998 two-layer tuning laws, one Euler step).
  double z[2], sig[2], dsig[2];
  for (int j = 0; j < 2; ++j) {
    z[j] = V[0][j] * xa[0] + V[1][j] * xa[1] + V[2][j] * xa[2];
    sig[j] = sigmoid(z[j]);
    dsig[j] = sig[j] * (1.0 - sig[j]);
  }
  const double sig_aug[3] = {1.0, sig[0], sig[1]};
  const double sigp_vx[3] = {0.0, dsig[0] * z[0], dsig[1] * z[1]};  // sigma' V^T x
  double w_expected[3][2], v_expected[3][2];
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 2; ++k) {
      w_expected[i][k] =
          W[i][k] +
          dt * config.f_gain * ((sig_aug[i] - sigp_vx[i]) * s[k] - config.kappa * s_norm * W[i][k]);
    }
  }
  for (int j = 0; j < 2; ++j) {
    const double ws = W[j + 1][0] * s[0] + W[j + 1][1] * s[1];  // (W s) of hidden unit j
    for (int i = 0; i < 3; ++i) {
      v_expected[i][j] =
          V[i][j] + dt * config.g_gain * (xa[i] * dsig[j] * ws - config.kappa * s_norm * V[i][j]);
    }
  }

  Eigen::VectorXd x(2), sv(2);
  x << xa[1], xa[2];
  sv << s[0], s[1];
  net.evaluate(x);
  net.update(sv, dt);
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 2; ++k) {
      EXPECT_NEAR(net.w()(i, k), w_expected[i][k], 1e-14) << "W " << i << "," << k;
      EXPECT_NEAR(net.v()(i, k), v_expected[i][k], 1e-14) << "V " << i << "," << k;
    }
  }
}

TEST(TwoLayerNet, EModificationShrinksWeightsWithoutSignal) {
  // e-modification: a W column whose output has no error (s_k = 0) gets no learning term, only
  // the decay -kappa F ||s|| W driven by the error on the other outputs.
  NeuralNetConfig config;
  config.hidden = 1;
  config.initial_v_range = 0.0;
  config.kappa = 0.5;
  TwoLayerNet net(config, 1, 2, 1);
  net.w() << 0.0, 4.0,  // bias row: output 1 has weight 4
      0.0, 0.0;
  Eigen::VectorXd x(1), s(2);
  x << 0.0;
  s << 1.0, 0.0;  // error only on output 0
  net.evaluate(x);
  net.update(s, 0.01);
  // Output 1 gets no learning term (s_1 = 0), only the decay (1 - kappa F dt ||s||) = 0.
  EXPECT_NEAR(net.w()(0, 1), 4.0 * (1.0 - 0.5 * 200.0 * 0.01 * 1.0), 1e-14);
}

TEST(TwoLayerNet, RobustTerm) {
  // gamma = -K_Z (||Z||_F + Z_B) s with ||Z||_F^2 = ||W||_F^2 + ||V||_F^2.
  NeuralNetConfig config;
  config.hidden = 2;
  config.kz = 2.0;
  config.zb = 10.0;
  config.initial_v_range = 0.0;
  TwoLayerNet net(config, 2, 2, 1);
  net.w()(0, 0) = 3.0;
  net.w()(1, 1) = 4.0;  // ||W|| = 5
  Eigen::VectorXd s(2);
  s << 0.5, -1.0;
  Eigen::VectorXd gamma = net.robust_term(s);
  EXPECT_NEAR(gamma(0), -2.0 * 15.0 * 0.5, 1e-12);
  EXPECT_NEAR(gamma(1), 2.0 * 15.0 * 1.0, 1e-12);
  net.v()(2, 1) = 12.0;  // ||Z|| = 13
  EXPECT_NEAR(net.robust_gain(), 2.0 * 23.0, 1e-12);
  config.kz = 0.0;
  TwoLayerNet off(config, 2, 2, 1);
  EXPECT_EQ(off.robust_term(s).norm(), 0.0);
}

TEST(TwoLayerNet, WrongSizesThrowInEveryBuildType) {
  NeuralNetConfig config;
  TwoLayerNet net(config, 6, 2, 1);
  EXPECT_THROW(net.evaluate(Eigen::VectorXd::Zero(5)), std::invalid_argument);
  net.evaluate(Eigen::VectorXd::Zero(6));
  EXPECT_THROW(net.update(Eigen::VectorXd::Zero(3), 0.01), std::invalid_argument);
  EXPECT_EQ(net.w().norm(), 0.0);  // nothing was written
  config.hidden = 0;
  EXPECT_THROW(TwoLayerNet(config, 6, 2, 1), std::invalid_argument);
  config.hidden = 10;
  EXPECT_THROW(TwoLayerNet(config, 6, 0, 1), std::invalid_argument);
}

TEST(NeuralNetConfig, ValidationKeys) {
  ConfigErrors errors;
  NeuralNetConfig{}.validate(errors);
  EXPECT_TRUE(errors.empty());

  NeuralNetConfig bad;
  bad.hidden = 0;
  bad.g_gain = 0.0;
  bad.kappa = -1.0;
  bad.kz = -0.1;
  bad.zb = std::nan("");
  bad.initial_v_range = -1.0;
  bad.validate(errors);
  ASSERT_EQ(errors.size(), 6u);
  EXPECT_EQ(errors[0].key, "hidden");
  EXPECT_EQ(errors[1].key, "g_gain");
  EXPECT_EQ(errors[2].key, "kappa");
  EXPECT_EQ(errors[3].key, "kz");
  EXPECT_EQ(errors[4].key, "zb");
  EXPECT_EQ(errors[5].key, "initial_v_range");

  NeuralNetConfig fast;
  fast.f_gain = 20000.0;  // docs/design.md §3.3: diverges with Euler updates at 10 ms
  errors.clear();
  fast.validate(errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].key, "f_gain");
  EXPECT_NE(errors[0].message.find("diverge"), std::string::npos);
  fast.f_gain = 5000.0;
  errors.clear();
  fast.validate(errors);
  EXPECT_TRUE(errors.empty());
  fast.f_gain = 0.0;
  fast.validate(errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].key, "f_gain");
}

}  // namespace
}  // namespace fleetform::control
