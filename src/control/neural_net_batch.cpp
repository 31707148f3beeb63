// The batched two-layer network (neural_net_batch.hpp): one kernel body over kNetLanes lanes in
// GCC vector registers, compiled for SSE2, AVX2 and AVX-512F (contraction off: the same bits on
// every level), chosen by common/simd.hpp.
#include "fleetform/control/neural_net_batch.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "common/simd_vector.hpp"

namespace fleetform::control {
namespace {

static_assert(kNetLanes == simd::kLanes, "the kernel's vector types hold 8 doubles");
using simd::load;
using simd::store;
constexpr std::size_t kL = kNetLanes;

/// Everything the kernel reads and writes, as raw arrays of lanes.
struct Kernel {
  int inputs, hidden, outputs;
  double *v, *w;
  const double *f_gain, *g_gain, *kappa, *kz, *zb;
  const double *x, *s, *dt, *active;
  double *f_hat, *robust;
  double* work;  // 4 * hidden lanes: pre-activation, sigma, sigma', sigma'^T W s

  /// The same arrays from lane `lane0` on (each entry's lanes are consecutive).
  Kernel from_lane(int lane0) const {
    Kernel c = *this;
    for (double** p : {&c.v, &c.w, &c.f_hat, &c.robust, &c.work}) *p += lane0;
    for (const double** p : {&c.f_gain, &c.g_gain, &c.kappa, &c.kz, &c.zb, &c.s, &c.dt, &c.active})
      *p += lane0;
    if (c.x) c.x += lane0;
    return c;
  }
};

FLEETFORM_INLINE const double* at(const double* base, int entry) {
  return base + static_cast<std::size_t>(entry) * kL;
}
FLEETFORM_INLINE double* at(double* base, int entry) {
  return base + static_cast<std::size_t>(entry) * kL;
}

/// One step of the lanes [0, lanes_of<V>) of k's arrays.
template <class V>
FLEETFORM_INLINE void step_body(const Kernel& k) {
  const int n_rows = k.inputs + 1, hidden = k.hidden, outputs = k.outputs;
  double* pre = k.work;
  double* sigma = at(pre, hidden);
  double* slope = at(sigma, hidden);
  double* back = at(slope, hidden);
  const V one = simd::splat<V>(1.0), zero = simd::splat<V>(0.0);
  // Forward pass (TwoLayerNet::evaluate): V^T [1; x] (the bias row first), sigma and sigma'.
  for (int c = 0; c < hidden; ++c) {
    V acc = load<V>(at(k.v, c));
    for (int r = 1; r < n_rows; ++r)
      acc = acc + load<V>(at(k.v, r * hidden + c)) * load<V>(at(k.x, r - 1));
    const V sig = simd::logistic_v(acc);
    store(at(pre, c), acc);
    store(at(sigma, c), sig);
    store(at(slope, c), sig * (one - sig));
  }
  // f_hat = W^T [1; sigma] and ||s||.
  V s_sq = zero;
  for (int j = 0; j < outputs; ++j) {
    const V s_j = load<V>(at(k.s, j));
    s_sq = s_sq + s_j * s_j;
    V acc = load<V>(at(k.w, j));
    for (int i = 1; i <= hidden; ++i)
      acc = acc + load<V>(at(k.w, i * outputs + j)) * load<V>(at(sigma, i - 1));
    store(at(k.f_hat, j), acc);
  }
  const V s_norm = simd::sqrt_v(s_sq);
  const auto active = load<V>(k.active) != zero;
  const V dt = load<V>(k.dt);
  const V f = load<V>(k.f_gain) * dt, g = load<V>(k.g_gain) * dt;
  const V kappa = load<V>(k.kappa);
  const V w_decay = one - (kappa * f) * s_norm;
  const V v_decay = one - (kappa * g) * s_norm;
  // TwoLayerNet::update: per row i of W, (W s)_i with the old weights; the output-layer regressor
  // sigma - sigma' V^T x (1 for the bias unit); W <- W w_decay + s_j (f regressor_i). The squares
  // of the old weights go into ||Z||_F on the way.
  V z_sq = zero;
  for (int i = 0; i <= hidden; ++i) {
    V w_s = zero;
    for (int j = 0; j < outputs; ++j)
      w_s = w_s + load<V>(at(k.w, i * outputs + j)) * load<V>(at(k.s, j));
    V regressor = one;
    if (i > 0) {
      const V sl = load<V>(at(slope, i - 1));
      regressor = load<V>(at(sigma, i - 1)) - sl * load<V>(at(pre, i - 1));
      store(at(back, i - 1), sl * w_s);  // sigma'^T W s
    }
    const V step = f * regressor;
    for (int j = 0; j < outputs; ++j) {
      double* entry = at(k.w, i * outputs + j);
      const V old = load<V>(entry);
      z_sq = z_sq + old * old;
      const V updated = old * w_decay + load<V>(at(k.s, j)) * step;
      store(entry, active ? updated : old);
    }
  }
  // V <- V v_decay + (sigma'^T W s)_c (g x_r), x_0 = 1 (the bias unit).
  for (int r = 0; r < n_rows; ++r) {
    const V gx = g * (r == 0 ? one : load<V>(at(k.x, r - 1)));
    for (int c = 0; c < hidden; ++c) {
      double* entry = at(k.v, r * hidden + c);
      const V old = load<V>(entry);
      z_sq = z_sq + old * old;
      const V updated = old * v_decay + load<V>(at(back, c)) * gx;
      store(entry, active ? updated : old);
    }
  }
  store(k.robust, load<V>(k.kz) * (simd::sqrt_v(z_sq) + load<V>(k.zb)));
}

/// The whole batch, one register-wide chunk of lanes after the other.
template <class V>
FLEETFORM_INLINE void step_chunks(const Kernel& k) {
  for (int lane0 = 0; lane0 < kNetLanes; lane0 += simd::lanes_of<V>)
    step_body<V>(k.from_lane(lane0));
}

using StepFn = void (*)(const Kernel&);

__attribute__((flatten)) void step_sse2(const Kernel& k) {
  step_chunks<simd::vd2>(k);
}
__attribute__((target("avx2"), flatten)) void step_avx2(const Kernel& k) {
  step_chunks<simd::vd4>(k);
}
// AVX-512F has FMA instructions: contraction is switched off so that the bits stay those of SSE2.
__attribute__((target("avx512f"), optimize("fp-contract=off"), flatten)) void step_avx512(
    const Kernel& k) {
  step_chunks<simd::vd8>(k);
}

StepFn step_of(SimdLevel level) {
  if (!simd_supported(level)) {
    throw std::invalid_argument("TwoLayerNetBatch::step: this CPU lacks " +
                                std::string(to_string(level)));
  }
  switch (level) {
    case SimdLevel::avx512:
      return step_avx512;
    case SimdLevel::avx2:
      return step_avx2;
    case SimdLevel::scalar:
    case SimdLevel::sse2:
      break;
  }
  return step_sse2;
}

void check_lane(int lane, const char* function) {
  if (lane < 0 || lane >= kNetLanes) {
    throw std::invalid_argument(std::string("TwoLayerNetBatch::") + function + ": lane " +
                                std::to_string(lane) + " is not in [0, " +
                                std::to_string(kNetLanes) + ")");
  }
}

}  // namespace

TwoLayerNetBatch::TwoLayerNetBatch(int inputs, int hidden, int outputs)
    : inputs_(inputs), hidden_(hidden), outputs_(outputs) {
  if (hidden < 1 || inputs < 0 || outputs < 1) {
    throw std::invalid_argument(
        "TwoLayerNetBatch: needs hidden >= 1, inputs >= 0 and outputs >= 1, got " +
        std::to_string(hidden) + ", " + std::to_string(inputs) + ", " + std::to_string(outputs));
  }
  const auto h = static_cast<std::size_t>(hidden), n = static_cast<std::size_t>(inputs),
             m = static_cast<std::size_t>(outputs);
  v_.assign((n + 1) * h * kL, 0.0);
  w_.assign((h + 1) * m * kL, 0.0);
  x_.assign(n, Lanes{});
  s_.assign(m, Lanes{});
  f_hat_.assign(m, Lanes{});
  work_.assign(4 * h * kL, 0.0);
}

void TwoLayerNetBatch::set_lane(int lane, const TwoLayerNet& net) {
  check_lane(lane, "set_lane");
  if (net.inputs() != inputs_ || net.hidden() != hidden_ || net.outputs() != outputs_) {
    throw std::invalid_argument("TwoLayerNetBatch::set_lane: the network's shape differs");
  }
  const auto l = static_cast<std::size_t>(lane);
  for (int r = 0; r <= inputs_; ++r) {
    for (int c = 0; c < hidden_; ++c) v_[(r * hidden_ + c) * kL + l] = net.v()(r, c);
  }
  for (int i = 0; i <= hidden_; ++i) {
    for (int j = 0; j < outputs_; ++j) w_[(i * outputs_ + j) * kL + l] = net.w()(i, j);
  }
  const NeuralNetConfig& c = net.config();
  f_gain_[l] = c.f_gain;
  g_gain_[l] = c.g_gain;
  kappa_[l] = c.kappa;
  kz_[l] = c.kz;
  zb_[l] = c.zb;
}

void TwoLayerNetBatch::get_lane(int lane, TwoLayerNet& net) const {
  check_lane(lane, "get_lane");
  if (net.inputs() != inputs_ || net.hidden() != hidden_ || net.outputs() != outputs_) {
    throw std::invalid_argument("TwoLayerNetBatch::get_lane: the network's shape differs");
  }
  const auto l = static_cast<std::size_t>(lane);
  for (int r = 0; r <= inputs_; ++r) {
    for (int c = 0; c < hidden_; ++c) net.v()(r, c) = v_[(r * hidden_ + c) * kL + l];
  }
  for (int i = 0; i <= hidden_; ++i) {
    for (int j = 0; j < outputs_; ++j) net.w()(i, j) = w_[(i * outputs_ + j) * kL + l];
  }
}

double TwoLayerNetBatch::w_norm(int lane) const {
  double sum = 0.0;
  for (std::size_t e = static_cast<std::size_t>(lane); e < w_.size(); e += kL) sum += w_[e] * w_[e];
  return std::sqrt(sum);
}

double TwoLayerNetBatch::v_norm(int lane) const {
  double sum = 0.0;
  for (std::size_t e = static_cast<std::size_t>(lane); e < v_.size(); e += kL) sum += v_[e] * v_[e];
  return std::sqrt(sum);
}

void TwoLayerNetBatch::step(std::optional<SimdLevel> level) {
  static const StepFn in_force =
      step_of(simd_level() == SimdLevel::scalar ? SimdLevel::sse2 : simd_level());
  const StepFn fn = level ? step_of(*level) : in_force;
  Kernel k;
  k.inputs = inputs_;
  k.hidden = hidden_;
  k.outputs = outputs_;
  k.v = v_.data();
  k.w = w_.data();
  k.f_gain = f_gain_.data();
  k.g_gain = g_gain_.data();
  k.kappa = kappa_.data();
  k.kz = kz_.data();
  k.zb = zb_.data();
  k.x = x_.empty() ? nullptr : x_.front().data();
  k.s = s_.front().data();
  k.dt = dt_s.data();
  k.active = active.data();
  k.f_hat = f_hat_.front().data();
  k.robust = robust_.data();
  k.work = work_.data();
  fn(k);
}

}  // namespace fleetform::control
