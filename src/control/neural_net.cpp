#include "fleetform/control/neural_net.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "fleetform/common/rng.hpp"

namespace fleetform::control {
namespace {
// Size preconditions are checked in every build type (Eigen's own checks vanish in Release and a
// wrong size would write out of bounds); the message is only built when a check fails.
void require_size(Eigen::Index size, Eigen::Index expected, const char* argument,
                  const char* function, const char* expected_name) {
  if (size == expected) return;
  throw std::invalid_argument(std::string("TwoLayerNet::") + function + ": " + argument + " has " +
                              std::to_string(size) + " elements, expected " + expected_name +
                              " = " + std::to_string(expected));
}

const NeuralNetConfig& checked_shape(const NeuralNetConfig& config, int inputs, int outputs) {
  if (config.hidden < 1 || inputs < 0 || outputs < 1) {
    throw std::invalid_argument(
        "TwoLayerNet: needs config.hidden >= 1, inputs >= 0 and outputs >= 1, got " +
        std::to_string(config.hidden) + ", " + std::to_string(inputs) + ", " +
        std::to_string(outputs));
  }
  return config;
}
}  // namespace

void NeuralNetConfig::validate(ConfigErrors& errors) const {
  // The weights are allocated when the controller is made: bounded so that no size overflows.
  require(errors, hidden >= 1 && hidden <= 10000, "hidden", "must be in [1, 10000] hidden units");
  require(errors, std::isfinite(f_gain) && f_gain > 0.0, "f_gain",
          "must be > 0 (output-layer learning rate F)");
  // docs/design.md §3.3: with explicit Euler updates at a 10 ms control period the network
  // degrades above F ~ 1,000-5,000 and diverges near 20,000 (the effective rate is ~F ||sigma||^2).
  require(errors, !(std::isfinite(f_gain) && f_gain > 5000.0), "f_gain",
          "must be <= 5000: the Euler-discretised tuning law degrades above F ~ 1000-5000 and "
          "diverges near 20000 at a 10 ms control period");
  require(errors, std::isfinite(g_gain) && g_gain > 0.0, "g_gain",
          "must be > 0 (hidden-layer learning rate G)");
  require(errors, std::isfinite(kappa) && kappa >= 0.0, "kappa", "must be >= 0 (e-modification)");
  require(errors, std::isfinite(kz) && kz >= 0.0, "kz", "must be >= 0 (robust-term gain K_Z)");
  require(errors, std::isfinite(zb) && zb >= 0.0, "zb", "must be >= 0 (ideal-weight bound Z_B)");
  require(errors, std::isfinite(initial_v_range) && initial_v_range >= 0.0, "initial_v_range",
          "must be >= 0");
}

TwoLayerNet::TwoLayerNet(const NeuralNetConfig& config, int inputs, int outputs, std::uint64_t seed)
    : config_(checked_shape(config, inputs, outputs)),
      w_(Eigen::MatrixXd::Zero(config.hidden + 1, outputs)),
      v_(inputs + 1, config.hidden),
      x_aug_(Eigen::VectorXd::Zero(inputs + 1)),
      sigma_aug_(Eigen::VectorXd::Zero(config.hidden + 1)),
      output_(Eigen::VectorXd::Zero(outputs)),
      hidden_grad_(Eigen::VectorXd::Zero(config.hidden)),
      w_s_(Eigen::VectorXd::Zero(config.hidden + 1)),
      hidden_pre_(Eigen::VectorXd::Zero(config.hidden)),
      w_grad_(Eigen::VectorXd::Zero(config.hidden + 1)) {
  // W_0 = 0 (the controller starts as its PD part); V_0 ~ U(-range, range) seeded, column-major,
  // so that the hidden units differ (Lewis et al. 1998 section 4).
  Rng rng(seed);
  for (Eigen::Index col = 0; col < v_.cols(); ++col) {
    for (Eigen::Index row = 0; row < v_.rows(); ++row) {
      v_(row, col) = rng.uniform(-config.initial_v_range, config.initial_v_range);
    }
  }
  x_aug_(0) = 1.0;
  sigma_aug_(0) = 1.0;
}

const Eigen::VectorXd& TwoLayerNet::evaluate(const Eigen::VectorXd& x) {
  require_size(x.size(), inputs(), "x", "evaluate", "inputs()");
  x_aug_(0) = 1.0;  // bias unit of the input layer
  x_aug_.tail(x_aug_.size() - 1) = x;
  hidden_pre_.noalias() = v_.transpose() * x_aug_;  // V^T x
  for (Eigen::Index i = 0; i < hidden_pre_.size(); ++i) {
    const double sig = 1.0 / (1.0 + std::exp(-hidden_pre_(i)));
    sigma_aug_(i + 1) = sig;
    hidden_grad_(i) = sig * (1.0 - sig);  // diagonal of sigma'
  }
  sigma_aug_(0) = 1.0;  // bias unit of the hidden layer
  output_.noalias() = w_.transpose() * sigma_aug_;
  return output_;
}

void TwoLayerNet::update(const Eigen::VectorXd& s, double dt_s) {
  require_size(s.size(), outputs(), "s", "update", "outputs()");
  // Lewis, Jagannathan & Yesildirek 1998 (two-layer tuning with e-modification), Euler step:
  //   W' = F sigma s^T - F sigma' V^T x s^T - kappa F ||s|| W
  //   V' = G x (sigma'^T W s)^T - kappa G ||s|| V
  // sigma' is (hidden+1) x hidden with a zero first row (the bias unit has no input). Both laws
  // use the weights of evaluate(), so W s is formed before W changes.
  const double s_norm = s.norm();
  w_s_.noalias() = w_ * s;
  // w_grad_ = sigma - sigma' V^T x (bias entry: 1 - 0).
  w_grad_(0) = 1.0;
  for (Eigen::Index i = 0; i < hidden_pre_.size(); ++i) {
    w_grad_(i + 1) = sigma_aug_(i + 1) - hidden_grad_(i) * hidden_pre_(i);
    hidden_grad_(i) *= w_s_(i + 1);  // now sigma'^T W s
  }
  const double f = config_.f_gain * dt_s;
  const double g = config_.g_gain * dt_s;
  // W <- (1 - kappa F ||s||) W + (F sigma-term) s^T and likewise V, each in one pass over the
  // (column-major) matrix: a scaling and a rank-1 update of small dynamic matrices, where Eigen's
  // two expressions per matrix cost more than the arithmetic. Every entry gets the same two
  // products and one sum, in the same order, as `W *= a; W += (f w_grad) s^T` -- the same bits.
  const double w_decay = 1.0 - config_.kappa * f * s_norm;
  const double v_decay = 1.0 - config_.kappa * g * s_norm;
  const Eigen::Index w_rows = w_.rows(), v_rows = v_.rows();
  for (Eigen::Index j = 0; j < w_.cols(); ++j) {
    double* column = w_.data() + j * w_rows;
    const double s_j = s(j);
    for (Eigen::Index i = 0; i < w_rows; ++i)
      column[i] = column[i] * w_decay + s_j * (f * w_grad_(i));
  }
  for (Eigen::Index j = 0; j < v_.cols(); ++j) {
    double* column = v_.data() + j * v_rows;
    const double h_j = hidden_grad_(j);
    for (Eigen::Index i = 0; i < v_rows; ++i)
      column[i] = column[i] * v_decay + h_j * (g * x_aug_(i));
  }
  // hidden_grad_ is rebuilt by the next evaluate().
}

double TwoLayerNet::robust_gain() const {
  // ||Z||_F with Z = diag(W, V): the off-diagonal blocks are zero.
  const double z_norm = std::sqrt(w_.squaredNorm() + v_.squaredNorm());
  return config_.kz * (z_norm + config_.zb);
}

Eigen::VectorXd TwoLayerNet::robust_term(const Eigen::VectorXd& s) const {
  return -robust_gain() * s;
}

}  // namespace fleetform::control
