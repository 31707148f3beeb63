#include "control/builtins.hpp"

namespace fleetform::control {
namespace {

// `nn_velocity` (Fierro & Lewis 1998; docs/design.md §3.2):
//   tau = B_bar^-1 (f_hat + K4 e_c - gamma),  f_hat = W^T sigma(V^T x),
//   x = [1, v, w, v_c, w_c, v_c', w_c'] (bias inside the net),  s = e_c,
//   gamma = -K_Z (||Z||_F + Z_B) e_c.
// f_hat learns f = M_bar v_c' + V_bar v + F + tau_d; with W_0 = 0 it starts as `pd`.
class NnVelocityController final : public DynamicController {
 public:
  static constexpr int kInputs = 6;

  NnVelocityController(const ControllerParams& params, const ControllerModel& model,
                       std::uint64_t seed)
      : k4_(vec2_param(params, "k4")),
        b_inv_(model::input_matrix_inverse(model.wheel_radius, model.half_track)),
        net_(network_config(params.at("network")), kInputs, 2, seed),
        x_(Eigen::VectorXd::Zero(kInputs)),
        s_(Eigen::VectorXd::Zero(2)) {}

  ControlOutput compute(const ControlInput& input) override {
    const Vec2 v(input.state.v, input.state.omega);
    const Vec2 e_c = input.command.velocity - v;
    x_ << v, input.command.velocity, input.command.acceleration;
    const Eigen::VectorXd& f_hat = net_.evaluate(x_);
    // -gamma = +K_Z (||Z|| + Z_B) e_c, with the weights that produced f_hat.
    const double robust = net_.robust_gain();
    const Vec2 force = Vec2(f_hat(0), f_hat(1)) + k4_.cwiseProduct(e_c) + robust * e_c;
    s_ << e_c;
    net_.update(s_, input.dt_s);
    ControlOutput out;
    out.wheel_torques = b_inv_ * force;
    return out;
  }

  std::optional<WeightNorms> weight_norms() const override {
    return WeightNorms{net_.w().norm(), net_.v().norm()};
  }

  std::optional<NnVelocityLaw> nn_velocity_law() const override {
    return NnVelocityLaw{k4_, b_inv_, &net_};
  }

 private:
  Vec2 k4_;
  Mat2 b_inv_;
  TwoLayerNet net_;
  Eigen::VectorXd x_, s_;
};

}  // namespace

ControllerDefinition nn_velocity_definition() {
  ControllerDefinition d;
  d.name = "nn_velocity";
  d.description = "two-layer NN on the velocity error (Fierro & Lewis 1998), online tuning";
  d.defaults["k4"] = vec2_value(100.0, 50.0);  // N s/m, N m s/rad
  d.defaults["network"] = network_params(NeuralNetConfig{});
  d.validate = [](const ControllerParams& p, ConfigErrors& errors) {
    require_positive_gains(p, "k4", "(N s/m, N m s/rad)", errors);
    validate_network_params(p, errors);
  };
  d.factory = [](const ControllerParams& p, const ControllerModel& model, std::uint64_t seed) {
    return std::make_unique<NnVelocityController>(p, model, seed);
  };
  return d;
}

}  // namespace fleetform::control
