#pragma once
// The two-layer network of neural_net.hpp for up to kNetLanes robots at once: the same forward
// pass f_hat = W^T sigma(V^T x), robust gain K_Z (||Z||_F + Z_B) and tuning-law Euler step
//   W <- W + dt (F sigma s^T - F sigma' V^T x s^T - kappa F ||s|| W)
//   V <- V + dt (G x (sigma'^T W s)^T - kappa G ||s|| V)
// as TwoLayerNet::evaluate / robust_gain / update, with the weights of every lane laid out as a
// structure of arrays (one entry of each matrix for all lanes side by side), vectorised over the
// lanes (SSE2, AVX2 or AVX-512F: the level in force, common/simd.hpp; all three give the same
// bits). docs/benchmarks.md ("Batched neural network and instruction sets") says what was chosen
// and measured.
//
// NOT bit-identical to TwoLayerNet: the matrix-vector products and the norm sum in another order
// and the logistic's exponential is a polynomial kernel (within about an ulp of the C library's),
// so one step agrees with TwoLayerNet's to round-off (tested at 1e-12 relative over many random
// states and steps). The tuning law's update of each weight has the same operations as
// TwoLayerNet::update. Nothing here allocates after construction.
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "fleetform/common/simd.hpp"
#include "fleetform/common/types.hpp"
#include "fleetform/control/neural_net.hpp"

namespace fleetform::control {

inline constexpr int kNetLanes = 8;

class TwoLayerNetBatch {
 public:
  using Lanes = std::array<double, kNetLanes>;

  /// Networks of one shape (as TwoLayerNet's: inputs without the bias unit); every lane starts
  /// empty (zero weights and gains, not active). Allocates everything here.
  /// @throws std::invalid_argument unless hidden >= 1, inputs >= 0 and outputs >= 1.
  TwoLayerNetBatch(int inputs, int hidden, int outputs);

  int inputs() const { return inputs_; }
  int hidden() const { return hidden_; }
  int outputs() const { return outputs_; }

  /// Copies the weights and the gains (config) of `net` into `lane`.
  /// @throws std::invalid_argument if lane is not in [0, kNetLanes) or net's shape differs.
  void set_lane(int lane, const TwoLayerNet& net);
  /// Writes the weights of `lane` into `net` (its gains are left alone).
  /// @throws std::invalid_argument as set_lane.
  void get_lane(int lane, TwoLayerNet& net) const;
  /// Frobenius norms of lane's W and V (as TwoLayerNet::w().norm(), v().norm(), to round-off).
  /// @pre 0 <= lane < kNetLanes (not checked: a hot-path accessor).
  double w_norm(int lane) const;
  double v_norm(int lane) const;

  /// Per-tick inputs, written by the caller before step(): x(k)[lane] is input k of the lane (no
  /// bias unit), s(j)[lane] its error signal, dt_s[lane] its Euler step, active[lane] != 0 for
  /// the lanes to step (the others keep their weights bit for bit).
  /// @pre 0 <= k < inputs(), 0 <= j < outputs() (not checked).
  Lanes& x(int k) { return x_[static_cast<std::size_t>(k)]; }
  Lanes& s(int j) { return s_[static_cast<std::size_t>(j)]; }
  Lanes dt_s{};
  Lanes active{};

  /// One control tick of the active lanes: f_hat(j) and robust_gain() from the weights as they
  /// were (TwoLayerNet::evaluate and robust_gain), then the tuning-law step with s and dt_s
  /// (TwoLayerNet::update). `level` (for tests and benchmarks): the kernel to use, default the
  /// level in force (SSE2 for `scalar`).
  /// @throws std::invalid_argument for a level this CPU lacks.
  void step(std::optional<SimdLevel> level = std::nullopt);
  /// Outputs of the last step(), per lane (unspecified for inactive lanes).
  const Lanes& f_hat(int j) const { return f_hat_[static_cast<std::size_t>(j)]; }
  const Lanes& robust_gain() const { return robust_; }

 private:
  int inputs_, hidden_, outputs_;
  // Weights, entry-major with the lanes innermost: v_[(r * hidden + c) * kNetLanes + lane] is
  // V(r, c) (r = 0 the bias unit's row), w_[(i * outputs + j) * kNetLanes + lane] is W(i, j).
  std::vector<double> v_, w_;
  // Gains per lane: F, G, kappa, K_Z, Z_B.
  Lanes f_gain_{}, g_gain_{}, kappa_{}, kz_{}, zb_{};
  std::vector<Lanes> x_, s_, f_hat_;
  Lanes robust_{};
  // Work arrays of step(), per hidden unit: pre-activation, sigma, sigma', (sigma'^T W s).
  std::vector<double> work_;
};

}  // namespace fleetform::control
