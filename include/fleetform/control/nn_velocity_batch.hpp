#pragma once
// `nn_velocity` controllers of up to kNetLanes robots run together (docs/benchmarks.md, "Batched
// neural network and instruction sets"): the law of nn_velocity.cpp,
//   tau = B_bar^-1 (f_hat + K4 e_c + K_Z (||Z||_F + Z_B) e_c),  x = [v, omega, v_c, omega_c,
//   v_c', omega_c'],  s = e_c,
// with the networks in one TwoLayerNetBatch. A lane takes over a controller's gains and weights
// (set_lane copies them); from then on the lane's weights are the ones that learn, and the
// controller's own network is left behind. Agrees with NnVelocityController::compute to
// round-off (tested); nothing here allocates after construction.
#include <array>
#include <optional>

#include "fleetform/common/simd.hpp"
#include "fleetform/common/types.hpp"
#include "fleetform/control/dynamic_controller.hpp"
#include "fleetform/control/neural_net_batch.hpp"

namespace fleetform::control {

class NnVelocityBatch {
 public:
  /// Lanes for networks of `hidden` hidden units; every lane empty.
  /// @throws std::invalid_argument unless hidden >= 1.
  explicit NnVelocityBatch(int hidden);

  int hidden() const { return net_.hidden(); }
  /// Whether `law` can take a lane here: a network of 6 inputs, 2 outputs and hidden() units.
  bool fits(const NnVelocityLaw& law) const;
  /// Copies the gains and weights of `law` into `lane`.
  /// @throws std::invalid_argument if lane is not in [0, kNetLanes), law.net is null or the law
  ///         does not fit().
  void set_lane(int lane, const NnVelocityLaw& law);
  /// Empties `lane` (its robot runs its own controller again, or none).
  /// @throws std::invalid_argument if lane is not in [0, kNetLanes).
  void clear_lane(int lane);
  bool has_lane(int lane) const { return used_[static_cast<std::size_t>(lane)]; }

  /// One control tick: for every lane with a controller and an input (inputs[lane] not null), the
  /// wheel torques its controller's compute() would give, and its network's tuning-law step.
  /// Lanes without input keep their weights. `level` as TwoLayerNetBatch::step.
  /// @throws std::invalid_argument for an input to an empty lane, or a level this CPU lacks.
  void compute(const std::array<const ControlInput*, kNetLanes>& inputs,
               std::array<Vec2, kNetLanes>& wheel_torques,
               std::optional<SimdLevel> level = std::nullopt);

  /// Weight norms of the lane's network (as its controller's weight_norms(), to round-off).
  WeightNorms weight_norms(int lane) const;
  const TwoLayerNetBatch& net() const { return net_; }

 private:
  TwoLayerNetBatch net_;
  std::array<Vec2, kNetLanes> k4_{};
  std::array<Mat2, kNetLanes> b_inv_{};
  std::array<bool, kNetLanes> used_{};
};

}  // namespace fleetform::control
