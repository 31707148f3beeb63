#include <cmath>

#include "control/builtins.hpp"

namespace fleetform::control {
namespace {

// `nn_point` (the paper's eqs. 26-36, corrected; docs/design.md §3.2, docs/model.md §3). Works on
// the control point P directly and ignores the kinematic command:
//   e = p_d - P, e' = p_d' - J(theta) v, r_f = e' + Lambda e  (the paper's "e' - Gamma e" has the
//   wrong sign), u_P = f_hat + K_v r_f - gamma, tau = B_bar^-1 J(theta)^T u_P.
// J^T maps a force at P to the body force/torque (virtual work: u_P . P' = (J^T u_P) . v).
// NN input x = [1, e, e', p_d', p_d'', cos theta, sin theta]: the paper's input holds the absolute
// position q_d, on which the point dynamics do not depend, and lacks the heading, on which they do.
class NnPointController final : public DynamicController {
 public:
  static constexpr int kInputs = 10;

  NnPointController(const ControllerParams& params, const ControllerModel& model,
                    std::uint64_t seed)
      : lambda_(number_param(params, "lambda")),
        kv_(number_param(params, "kv")),
        lookahead_(model.lookahead),
        b_inv_(model::input_matrix_inverse(model.wheel_radius, model.half_track)),
        net_(network_config(params.at("network")), kInputs, 2, seed),
        x_(Eigen::VectorXd::Zero(kInputs)),
        s_(Eigen::VectorXd::Zero(2)) {}

  ControlOutput compute(const ControlInput& input) override {
    const model::RobotState& q = input.state;
    const Reference& ref = input.reference;
    const Mat2 j = model::point_jacobian(q.theta, lookahead_);
    const Vec2 e = ref.point - model::control_point(q, lookahead_);
    const Vec2 e_dot = ref.point_velocity - j * Vec2(q.v, q.omega);
    const Vec2 r_f = e_dot + lambda_ * e;
    x_ << e, e_dot, ref.point_velocity, ref.point_acceleration, std::cos(q.theta),
        std::sin(q.theta);
    const Eigen::VectorXd& f_hat = net_.evaluate(x_);
    const double robust = net_.robust_gain();  // -gamma = K_Z (||Z|| + Z_B) r_f
    const Vec2 u_p = Vec2(f_hat(0), f_hat(1)) + kv_ * r_f + robust * r_f;
    s_ << r_f;
    net_.update(s_, input.dt_s);
    ControlOutput out;
    out.wheel_torques = b_inv_ * (j.transpose() * u_p);
    return out;
  }

  std::optional<WeightNorms> weight_norms() const override {
    return WeightNorms{net_.w().norm(), net_.v().norm()};
  }

 private:
  double lambda_, kv_, lookahead_;
  Mat2 b_inv_;
  TwoLayerNet net_;
  Eigen::VectorXd x_, s_;
};

}  // namespace

ControllerDefinition nn_point_definition() {
  ControllerDefinition d;
  d.name = "nn_point";
  d.description = "two-layer NN on the control point's filtered error (the paper's controller)";
  d.defaults["lambda"] = 2.0;  // 1/s, r_f = e' + lambda e
  d.defaults["kv"] = 50.0;     // N s/m, gain on r_f
  d.defaults["network"] = network_params(NeuralNetConfig{});
  d.validate = [](const ControllerParams& p, ConfigErrors& errors) {
    require_positive(p, "lambda", "1/s (filtered error r_f = e' + lambda e)", errors);
    require_positive(p, "kv", "N s/m (gain on r_f)", errors);
    validate_network_params(p, errors);
  };
  d.factory = [](const ControllerParams& p, const ControllerModel& model, std::uint64_t seed) {
    return std::make_unique<NnPointController>(p, model, seed);
  };
  return d;
}

}  // namespace fleetform::control
