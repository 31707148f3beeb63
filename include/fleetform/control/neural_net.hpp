#pragma once
// Two-layer neural network with online tuning (Lewis, Jagannathan & Yesildirek 1998), shared by
// nn_velocity and nn_point:  f_hat = W^T sigma(V^T x), with a bias unit in x and in sigma.
//   W' = F sigma s^T - F sigma' V^T x s^T - kappa F ||s|| W
//   V' = G x (sigma'^T W s)^T - kappa G ||s|| V
// Weights are updated with an explicit Euler step of the control period.
#include <Eigen/Core>
#include <cstdint>

#include "fleetform/common/config_error.hpp"

namespace fleetform::control {

struct NeuralNetConfig {
  int hidden = 10;               // hidden units (plus one bias unit)
  double f_gain = 200.0;         // F = f_gain * I, output-layer learning rate
  double g_gain = 10.0;          // G = g_gain * I, hidden-layer learning rate
  double kappa = 0.01;           // e-modification gain
  double kz = 0.0;               // robust-term gain K_Z (gamma = -K_Z (||Z||_F + Z_B) s)
  double zb = 10.0;              // bound Z_B on the ideal weights
  double initial_v_range = 1.0;  // V_0 ~ U(-range, range), seeded; W_0 = 0
  /// Appends one error per invalid field (key = YAML key; f_gain > 5000 is rejected); never throws.
  void validate(ConfigErrors& errors) const;
};

class TwoLayerNet {
 public:
  /// inputs excludes the bias unit; outputs is 2 for both controllers. Allocates every work vector
  /// here, so evaluate() and update() never allocate. The learning gains are not checked here
  /// (see NeuralNetConfig::validate). @throws std::invalid_argument unless config.hidden >= 1,
  /// inputs >= 0 and outputs >= 1.
  TwoLayerNet(const NeuralNetConfig& config, int inputs, int outputs, std::uint64_t seed);

  /// f_hat for input x (size inputs, no bias unit), in the units of the controller's force.
  /// Caches sigma for the following update().
  /// @throws std::invalid_argument if x.size() != inputs().
  const Eigen::VectorXd& evaluate(const Eigen::VectorXd& x);
  /// Tuning law step with error signal s (size outputs), using the x and sigma of evaluate().
  /// Call evaluate() once before every update() (the update reuses its cached intermediates).
  /// dt_s: the Euler step (s), normally the control period.
  /// @throws std::invalid_argument if s.size() != outputs() (the weights are then unchanged).
  void update(const Eigen::VectorXd& s, double dt_s);
  /// Robust term gamma = -K_Z (||Z||_F + Z_B) s, Z = diag(W, V). Allocates (tests, tools).
  Eigen::VectorXd robust_term(const Eigen::VectorXd& s) const;
  /// K_Z (||Z||_F + Z_B), so that gamma = -robust_gain() * s without allocating (hot path).
  double robust_gain() const;

  /// The shape and gains it was built with.
  const NeuralNetConfig& config() const { return config_; }
  int inputs() const { return static_cast<int>(v_.rows()) - 1; }
  int hidden() const { return static_cast<int>(v_.cols()); }
  int outputs() const { return static_cast<int>(w_.cols()); }

  const Eigen::MatrixXd& w() const { return w_; }  // (hidden+1) x outputs
  const Eigen::MatrixXd& v() const { return v_; }  // (inputs+1) x hidden
  Eigen::MatrixXd& w() { return w_; }
  Eigen::MatrixXd& v() { return v_; }

 private:
  NeuralNetConfig config_;
  Eigen::MatrixXd w_, v_;
  // Preallocated work vectors (no allocation in evaluate/update): augmented input [1; x],
  // augmented hidden output [1; sigma], f_hat, diag(sigma') (then sigma'^T W s), W s,
  // hidden pre-activation V^T x, and the output-layer regressor sigma - sigma' V^T x.
  Eigen::VectorXd x_aug_, sigma_aug_, output_, hidden_grad_, w_s_, hidden_pre_, w_grad_;
};

}  // namespace fleetform::control
