#include "control/nn_point.hpp"

#include <cmath>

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

  NnPointController(const DynamicControllerConfig& config, const ControllerModel& model,
                    std::uint64_t seed)
      : lambda_(config.lambda),
        kv_(config.kv),
        lookahead_(model.lookahead),
        b_inv_(model::input_matrix_inverse(model.wheel_radius, model.half_track)),
        net_(config.network, kInputs, 2, seed),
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

  std::array<double, 2> weight_norms() const override { return {net_.w().norm(), net_.v().norm()}; }

 private:
  double lambda_, kv_, lookahead_;
  Mat2 b_inv_;
  TwoLayerNet net_;
  Eigen::VectorXd x_, s_;
};

}  // namespace

std::unique_ptr<DynamicController> make_nn_point_controller(const DynamicControllerConfig& config,
                                                            const ControllerModel& model,
                                                            std::uint64_t seed) {
  return std::make_unique<NnPointController>(config, model, seed);
}

}  // namespace fleetform::control
