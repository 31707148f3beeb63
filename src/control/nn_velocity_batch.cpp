// NnVelocityBatch (nn_velocity_batch.hpp): the nn_velocity law around a TwoLayerNetBatch. The
// network dominates the cost; the law's few products per lane stay scalar.
#include "fleetform/control/nn_velocity_batch.hpp"

#include <stdexcept>
#include <string>

namespace fleetform::control {
namespace {

constexpr int kInputs = 6;  // [v, omega, v_c, omega_c, v_c', omega_c'], as nn_velocity.cpp

void check_lane(int lane, const char* function) {
  if (lane < 0 || lane >= kNetLanes) {
    throw std::invalid_argument(std::string("NnVelocityBatch::") + function + ": lane " +
                                std::to_string(lane) + " is not in [0, " +
                                std::to_string(kNetLanes) + ")");
  }
}

}  // namespace

NnVelocityBatch::NnVelocityBatch(int hidden) : net_(kInputs, hidden, 2) {
  b_inv_.fill(Mat2::Zero());
}

bool NnVelocityBatch::fits(const NnVelocityLaw& law) const {
  return law.net && law.net->inputs() == kInputs && law.net->outputs() == 2 &&
         law.net->hidden() == net_.hidden();
}

void NnVelocityBatch::set_lane(int lane, const NnVelocityLaw& law) {
  check_lane(lane, "set_lane");
  if (!fits(law)) {
    throw std::invalid_argument(
        "NnVelocityBatch::set_lane: the law's network is missing or not "
        "of 6 inputs, 2 outputs and " +
        std::to_string(net_.hidden()) + " hidden units");
  }
  net_.set_lane(lane, *law.net);
  const auto l = static_cast<std::size_t>(lane);
  k4_[l] = law.k4;
  b_inv_[l] = law.b_inv;
  used_[l] = true;
}

void NnVelocityBatch::clear_lane(int lane) {
  check_lane(lane, "clear_lane");
  used_[static_cast<std::size_t>(lane)] = false;
}

void NnVelocityBatch::compute(const std::array<const ControlInput*, kNetLanes>& inputs,
                              std::array<Vec2, kNetLanes>& wheel_torques,
                              std::optional<SimdLevel> level) {
  for (std::size_t l = 0; l < kNetLanes; ++l) {
    const ControlInput* in = inputs[l];
    net_.active[l] = in ? 1.0 : 0.0;
    if (!in) {
      // Zeros keep every intermediate of the idle lane finite (its weights are not written).
      for (int k = 0; k < kInputs; ++k) net_.x(k)[l] = 0.0;
      net_.s(0)[l] = net_.s(1)[l] = 0.0;
      net_.dt_s[l] = 0.0;
      continue;
    }
    if (!used_[l]) {
      throw std::invalid_argument("NnVelocityBatch::compute: lane " + std::to_string(l) +
                                  " has an input but no controller");
    }
    const Vec2& vc = in->command.velocity;
    const Vec2& ac = in->command.acceleration;
    net_.x(0)[l] = in->state.v;
    net_.x(1)[l] = in->state.omega;
    net_.x(2)[l] = vc.x();
    net_.x(3)[l] = vc.y();
    net_.x(4)[l] = ac.x();
    net_.x(5)[l] = ac.y();
    net_.s(0)[l] = vc.x() - in->state.v;  // e_c = v_c - v
    net_.s(1)[l] = vc.y() - in->state.omega;
    net_.dt_s[l] = in->dt_s;
  }
  net_.step(level);
  for (std::size_t l = 0; l < kNetLanes; ++l) {
    if (!inputs[l]) continue;
    const Vec2 e_c(net_.s(0)[l], net_.s(1)[l]);
    const double robust = net_.robust_gain()[l];  // -gamma = K_Z (||Z|| + Z_B) e_c
    const Vec2 force =
        Vec2(net_.f_hat(0)[l], net_.f_hat(1)[l]) + k4_[l].cwiseProduct(e_c) + robust * e_c;
    wheel_torques[l] = b_inv_[l] * force;
  }
}

WeightNorms NnVelocityBatch::weight_norms(int lane) const {
  return WeightNorms{net_.w_norm(lane), net_.v_norm(lane)};
}

}  // namespace fleetform::control
