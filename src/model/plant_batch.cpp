// Batched plant (plant_batch.hpp): GCC vector extensions, one kernel body (a template over the
// register's vector type, run on the kPlantLanes lanes chunk by chunk) compiled for SSE2 (the
// baseline), AVX2 and AVX-512F, the level in force (common/simd.hpp: the widest the CPU has, or
// FLEETFORM_SIMD) chosen once. No a * b + c is contracted into an FMA (SSE2 and AVX2 have none,
// AVX-512F has it switched off), so all three give the same bits on every lane.
#include "fleetform/model/plant_batch.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>

#include "common/simd_vector.hpp"
#include "fleetform/common/simd.hpp"

namespace fleetform::model {
namespace {

static_assert(kPlantLanes == simd::kLanes, "the kernel's vector types hold 8 doubles");
using simd::abs_v;
using simd::as_bits;
using simd::bits_t;
using simd::inverse_factorial;
using simd::kRoundMagic;
using simd::kSignBit;
using simd::lanes_of;
using simd::store;

// ---- sin and cos ---------------------------------------------------------------------------
// x = k pi/2 + r with |r| <= pi/4 (Cody-Waite: pi/2 split into two 32-bit parts and a rest, so
// k * part is exact for |k| < 2^21), then Taylor polynomials of sin r (to r^17) and cos r (to
// r^18), whose truncation errors (< 1e-19) are far below an ulp. Arguments with |x| > 1e5 (and
// NaN) take the C library's sin and cos, lane by lane.
constexpr double kTwoOverPi = 0x1.45f306dc9c883p-1;
constexpr double kPiOver2Part1 = 0x1.921fb544p+0;
constexpr double kPiOver2Part2 = 0x1.0b4611a6p-34;
constexpr double kPiOver2Part3 = 0x1.3198a2e037073p-69;
constexpr double kReduceLimit = 1e5;

template <class V>
FLEETFORM_INLINE void sin_cos_v(const V& x, V& sin_out, V& cos_out) {
  const V shifted = x * simd::splat<V>(kTwoOverPi) + simd::splat<V>(kRoundMagic);
  const V k = shifted - simd::splat<V>(kRoundMagic);
  const bits_t<V> quadrant = as_bits(shifted) & 3u;
  const V r = ((x - k * simd::splat<V>(kPiOver2Part1)) - k * simd::splat<V>(kPiOver2Part2)) -
              k * simd::splat<V>(kPiOver2Part3);
  const V z = r * r;
  // sin r = r + r z (-1/3! + z (1/5! - ...)), cos r = 1 - z/2 + z^2 (1/4! - z (1/6! ...)).
  V ps = simd::splat<V>(inverse_factorial(17));
  ps = ps * z - simd::splat<V>(inverse_factorial(15));
  ps = ps * z + simd::splat<V>(inverse_factorial(13));
  ps = ps * z - simd::splat<V>(inverse_factorial(11));
  ps = ps * z + simd::splat<V>(inverse_factorial(9));
  ps = ps * z - simd::splat<V>(inverse_factorial(7));
  ps = ps * z + simd::splat<V>(inverse_factorial(5));
  ps = ps * z - simd::splat<V>(inverse_factorial(3));
  const V sin_r = r + (r * z) * ps;
  V pc = simd::splat<V>(-inverse_factorial(18));
  pc = pc * z + simd::splat<V>(inverse_factorial(16));
  pc = pc * z - simd::splat<V>(inverse_factorial(14));
  pc = pc * z + simd::splat<V>(inverse_factorial(12));
  pc = pc * z - simd::splat<V>(inverse_factorial(10));
  pc = pc * z + simd::splat<V>(inverse_factorial(8));
  pc = pc * z - simd::splat<V>(inverse_factorial(6));
  pc = pc * z + simd::splat<V>(inverse_factorial(4));
  const V cos_r = (simd::splat<V>(1.0) - simd::splat<V>(0.5) * z) + (z * z) * pc;
  // Quadrant q = k mod 4: sin x = (s, c, -s, -c)[q], cos x = (c, -s, -c, s)[q].
  const auto odd = (quadrant & 1u) != 0u;
  const V sin_base = odd ? cos_r : sin_r;
  const V cos_base = odd ? sin_r : cos_r;
  const bits_t<V> sin_sign = (quadrant & 2u) << 62;
  const bits_t<V> cos_sign = ((quadrant + 1u) & 2u) << 62;
  sin_out = simd::as_double<V>(as_bits(sin_base) ^ sin_sign);
  cos_out = simd::as_double<V>(as_bits(cos_base) ^ cos_sign);
  const auto outside = !(abs_v(x) <= simd::splat<V>(kReduceLimit));
  if (simd::any_lane(outside)) {
    for (int i = 0; i < lanes_of<V>; ++i) {
      if (outside[i] != 0) {
        sin_out[i] = std::sin(x[i]);
        cos_out[i] = std::cos(x[i]);
      }
    }
  }
}

// ---- tanh ----------------------------------------------------------------------------------
// tanh |x| = e / (e + 2) with e = expm1(2 |x|) = 2^k expm1(r) + (2^k - 1), 2 |x| = k ln 2 + r,
// |r| <= ln2 / 2, expm1 r by its Taylor polynomial to r^14 (truncation < 1e-18 relative); 1 for
// |x| >= 22 (as the C library: tanh rounds to 1 there); the sign of x restored. NaN stays NaN.
template <class V>
FLEETFORM_INLINE V tanh_v(const V& x) {
  const V a = abs_v(x);
  const V sign = simd::as_double<V>(as_bits(x) & kSignBit);
  // Friction of a moving robot: |v| / smoothing is mostly far beyond 22, every lane 1 (and NaN
  // fails the test, so it still goes through the formula).
  const auto saturated = a >= simd::splat<V>(22.0);
  if (simd::all_lanes(saturated))
    return simd::as_double<V>(as_bits(simd::splat<V>(1.0)) | as_bits(sign));
  const simd::Ln2Reduced<V> reduced = simd::reduce_ln2(a + a);
  const V expm1_r = simd::expm1_reduced(reduced.r);
  // 2^k: garbage in the lanes with |x| >= 22, which are replaced below.
  const V two_k = simd::pow2_of(reduced);
  const V e = two_k * expm1_r + (two_k - simd::splat<V>(1.0));
  const V t = e / (e + simd::splat<V>(2.0));
  const V magnitude = saturated ? simd::splat<V>(1.0) : t;
  return simd::as_double<V>(as_bits(magnitude) | as_bits(sign));
}

// ---- the RK4 kernel ------------------------------------------------------------------------

template <class V>
struct Derivative {
  V x, y, theta, v, omega;
};

/// Time-dependent inputs at one time: mass properties (payload step) and the disturbance.
template <class V>
struct AtTime {
  V mb, inv_mass, inv_inertia_total, dist_v, dist_omega;
};

/// One mass configuration (without or with the payload): m, m b and the reciprocals of m and of
/// I + m b^2 (the divisions of the scalar step become multiplications: round-off only).
template <class V>
struct MassSet {
  V mb, inv_mass, inv_inertia_total;
};

template <class V>
struct Params {
  V force, torque, com_offset, payload_time, viscous, coulomb, inv_smoothing;
  V amplitude, cos_forward, sin_forward, cos_rotation, sin_rotation;
  MassSet<V> empty, loaded;
  // Disturbance table shared by every lane with a disturbance (the usual case: one frequency),
  // else null and the lanes' own tables are gathered.
  const DisturbanceTrig* common_trig;
  bool any_trig;  // some lane has a disturbance
};

template <class V>
FLEETFORM_INLINE MassSet<V> mass_set(const V& mass, const V& inertia_com, const V& b) {
  MassSet<V> m;
  m.mb = mass * b;
  m.inv_mass = simd::splat<V>(1.0) / mass;
  m.inv_inertia_total = simd::splat<V>(1.0) / (inertia_com + mass * b * b);
  return m;
}

template <class V>
FLEETFORM_INLINE AtTime<V> at_time(const Params<V>& p, const PlantBatch& b, int lane0, int substep,
                                   int which, double t_s) {
  // mass_properties(): the payload is added once t >= payload.time (when payload.time >= 0).
  const V t = simd::splat<V>(t_s);
  const auto loaded = (p.payload_time >= simd::splat<V>(0.0)) & (t >= p.payload_time);
  AtTime<V> a;
  a.mb = loaded ? p.loaded.mb : p.empty.mb;
  a.inv_mass = loaded ? p.loaded.inv_mass : p.empty.inv_mass;
  a.inv_inertia_total = loaded ? p.loaded.inv_inertia_total : p.empty.inv_inertia_total;
  // disturbance(): amplitude * (sin a cos phi + cos a sin phi) per channel, a from the table.
  V sa, ca;
  if (p.common_trig) {
    sa = simd::splat<V>(p.common_trig[substep].sin_a[which]);
    ca = simd::splat<V>(p.common_trig[substep].cos_a[which]);
  } else if (!p.any_trig) {
    return a.dist_v = a.dist_omega = simd::splat<V>(0.0), a;
  } else {
    sa = simd::splat<V>(0.0);
    ca = simd::splat<V>(1.0);
    for (int i = 0; i < lanes_of<V>; ++i) {
      if (const DisturbanceTrig* trig = b.trig[lane0 + i]) {
        sa[i] = trig[substep].sin_a[which];
        ca[i] = trig[substep].cos_a[which];
      }
    }
  }
  const auto still = p.amplitude == simd::splat<V>(0.0);
  a.dist_v = still ? simd::splat<V>(0.0) : p.amplitude * (sa * p.cos_forward + ca * p.sin_forward);
  a.dist_omega =
      still ? simd::splat<V>(0.0) : p.amplitude * (sa * p.cos_rotation + ca * p.sin_rotation);
  return a;
}

template <class V>
FLEETFORM_INLINE V friction_v(const Params<V>& p, const V& speed) {
  return p.viscous * speed + p.coulomb * tanh_v(speed * p.inv_smoothing);
}

template <class V>
FLEETFORM_INLINE Derivative<V> derivative(const Params<V>& p, const AtTime<V>& a, const V& theta,
                                          const V& v, const V& omega) {
  V s, c;
  sin_cos_v(theta, s, c);
  Derivative<V> d;
  d.x = v * c;
  d.y = v * s;
  d.theta = omega;
  d.v = (p.force - friction_v(p, v) - a.dist_v + a.mb * omega * omega) * a.inv_mass;
  d.omega =
      (p.torque - friction_v(p, omega) - a.dist_omega - a.mb * v * omega) * a.inv_inertia_total;
  return d;
}

/// The sub-steps of the lanes [lane0, lane0 + lanes_of<V>) of the batch.
template <class V>
FLEETFORM_INLINE void substeps_chunk(PlantBatch& b, int lane0, double t_s, double dt_s,
                                     int substeps) {
  Params<V> p;
  p.force = simd::load<V>(b.force.data() + lane0);
  p.torque = simd::load<V>(b.torque.data() + lane0);
  p.com_offset = simd::load<V>(b.com_offset.data() + lane0);
  p.payload_time = simd::load<V>(b.payload_time.data() + lane0);
  p.viscous = simd::load<V>(b.viscous.data() + lane0);
  p.coulomb = simd::load<V>(b.coulomb.data() + lane0);
  p.inv_smoothing = simd::splat<V>(1.0) / simd::load<V>(b.smoothing.data() + lane0);
  const V mass = simd::load<V>(b.mass.data() + lane0),
          inertia = simd::load<V>(b.inertia.data() + lane0);
  p.empty = mass_set(mass, inertia, p.com_offset);
  p.loaded = mass_set(mass + simd::load<V>(b.payload_mass.data() + lane0),
                      inertia + simd::load<V>(b.payload_inertia.data() + lane0), p.com_offset);
  p.common_trig = nullptr;
  bool uniform = true;
  for (int i = lane0; i < lane0 + lanes_of<V>; ++i) {
    if (!b.trig[i]) continue;
    if (!p.common_trig) p.common_trig = b.trig[i];
    uniform = uniform && b.trig[i] == p.common_trig;
  }
  p.any_trig = p.common_trig != nullptr;
  if (!uniform) p.common_trig = nullptr;
  p.amplitude = simd::load<V>(b.amplitude.data() + lane0);
  p.cos_forward = simd::load<V>(b.cos_forward.data() + lane0);
  p.sin_forward = simd::load<V>(b.sin_forward.data() + lane0);
  p.cos_rotation = simd::load<V>(b.cos_rotation.data() + lane0);
  p.sin_rotation = simd::load<V>(b.sin_rotation.data() + lane0);
  V x = simd::load<V>(b.x.data() + lane0), y = simd::load<V>(b.y.data() + lane0),
    theta = simd::load<V>(b.theta.data() + lane0);
  V v = simd::load<V>(b.v.data() + lane0), omega = simd::load<V>(b.omega.data() + lane0);
  V v_sum = simd::splat<V>(0.0), omega_sum = simd::splat<V>(0.0);
  const double h = dt_s;
  const V half_h = simd::splat<V>(0.5 * h), full_h = simd::splat<V>(h),
          sixth_h = simd::splat<V>(h / 6.0);
  const V two = simd::splat<V>(2.0);
  for (int s = 0; s < substeps; ++s) {
    const double ts = t_s + s * h;  // as the simulation forms the start of each sub-step
    const AtTime<V> a0 = at_time(p, b, lane0, s, 0, ts);
    const AtTime<V> a1 = at_time(p, b, lane0, s, 1, ts + 0.5 * h);
    const AtTime<V> a2 = at_time(p, b, lane0, s, 2, ts + h);
    const Derivative<V> k1 = derivative(p, a0, theta, v, omega);
    const Derivative<V> k2 =
        derivative(p, a1, theta + half_h * k1.theta, v + half_h * k1.v, omega + half_h * k1.omega);
    const Derivative<V> k3 =
        derivative(p, a1, theta + half_h * k2.theta, v + half_h * k2.v, omega + half_h * k2.omega);
    const Derivative<V> k4 =
        derivative(p, a2, theta + full_h * k3.theta, v + full_h * k3.v, omega + full_h * k3.omega);
    x = x + sixth_h * (k1.x + two * k2.x + two * k3.x + k4.x);
    y = y + sixth_h * (k1.y + two * k2.y + two * k3.y + k4.y);
    theta = theta + sixth_h * (k1.theta + two * k2.theta + two * k3.theta + k4.theta);
    v = v + sixth_h * (k1.v + two * k2.v + two * k3.v + k4.v);
    omega = omega + sixth_h * (k1.omega + two * k2.omega + two * k3.omega + k4.omega);
    v_sum = v_sum + v;
    omega_sum = omega_sum + omega;
  }
  store(b.x.data() + lane0, x);
  store(b.y.data() + lane0, y);
  store(b.theta.data() + lane0, theta);
  store(b.v.data() + lane0, v);
  store(b.omega.data() + lane0, omega);
  store(b.v_sum.data() + lane0, v_sum);
  store(b.omega_sum.data() + lane0, omega_sum);
}

template <class V>
FLEETFORM_INLINE void substeps_body(PlantBatch& b, double t_s, double dt_s, int substeps) {
  for (int lane0 = 0; lane0 < kPlantLanes; lane0 += lanes_of<V>)
    substeps_chunk<V>(b, lane0, t_s, dt_s, substeps);
}

template <class V>
FLEETFORM_INLINE void sin_cos_body(const double* x, double* s, double* c) {
  for (int i = 0; i < kPlantLanes; i += lanes_of<V>) {
    V sv, cv;
    sin_cos_v(simd::load<V>(x + i), sv, cv);
    store(s + i, sv);
    store(c + i, cv);
  }
}
template <class V>
FLEETFORM_INLINE void tanh_body(const double* x, double* out) {
  for (int i = 0; i < kPlantLanes; i += lanes_of<V>) store(out + i, tanh_v(simd::load<V>(x + i)));
}

// One entry point per instruction set; `flatten` inlines the whole kernel into each.
struct Kernels {
  void (*substeps)(PlantBatch&, double, double, int);
  void (*sin_cos)(const double*, double*, double*);
  void (*tanh)(const double*, double*);
  const char* isa;
};

__attribute__((flatten)) void substeps_sse2(PlantBatch& b, double t, double h, int n) {
  substeps_body<simd::vd2>(b, t, h, n);
}
__attribute__((flatten)) void sin_cos_sse2(const double* x, double* s, double* c) {
  sin_cos_body<simd::vd2>(x, s, c);
}
__attribute__((flatten)) void tanh_sse2(const double* x, double* out) {
  tanh_body<simd::vd2>(x, out);
}
#define FLEETFORM_KERNELS(isa, vector, attributes)                           \
  attributes void substeps_##isa(PlantBatch& b, double t, double h, int n) { \
    substeps_body<vector>(b, t, h, n);                                       \
  }                                                                          \
  attributes void sin_cos_##isa(const double* x, double* s, double* c) {     \
    sin_cos_body<vector>(x, s, c);                                           \
  }                                                                          \
  attributes void tanh_##isa(const double* x, double* out) {                 \
    tanh_body<vector>(x, out);                                               \
  }

FLEETFORM_KERNELS(avx2, simd::vd4, __attribute__((target("avx2"), flatten)))
// AVX-512F has FMA instructions: contraction is switched off so that the bits stay those of SSE2.
FLEETFORM_KERNELS(avx512f, simd::vd8,
                  __attribute__((target("avx512f"), optimize("fp-contract=off"), flatten)))
#undef FLEETFORM_KERNELS

constexpr Kernels kAllKernels[] = {
    {substeps_sse2, sin_cos_sse2, tanh_sse2, "sse2"},
    {substeps_avx2, sin_cos_avx2, tanh_avx2, "avx2"},
    {substeps_avx512f, sin_cos_avx512f, tanh_avx512f, "avx512f"},
};

SimdLevel level_of(const Kernels& k) {
  const std::string_view isa = k.isa;
  if (isa == "avx512f") return SimdLevel::avx512;
  if (isa == "avx2") return SimdLevel::avx2;
  return SimdLevel::sse2;
}

bool supported(const Kernels& k) {
  return simd_supported(level_of(k));
}

/// The kernels of the level in force (common/simd.hpp); SSE2 for `scalar`, where the engine does
/// not use the batch at all. Chosen once.
const Kernels& kernels() {
  static const Kernels* chosen = [] {
    const SimdLevel level = simd_level();
    for (const Kernels& candidate : kAllKernels) {
      if (level_of(candidate) == level) return &candidate;
    }
    return &kAllKernels[0];
  }();
  return *chosen;
}

/// Applies an 8-lane function to spans of any length (the tail padded with zeros).
template <class F>
void by_chunks(std::span<const double> x, F&& f) {
  for (std::size_t i = 0; i < x.size(); i += kPlantLanes) {
    double in[kPlantLanes] = {};
    const std::size_t n = std::min<std::size_t>(kPlantLanes, x.size() - i);
    std::memcpy(in, x.data() + i, n * sizeof(double));
    f(in, i, n);
  }
}

}  // namespace

void PlantBatch::clear() {
  for (int lane = 0; lane < kPlantLanes; ++lane) {
    x[lane] = y[lane] = theta[lane] = v[lane] = omega[lane] = 0.0;
    force[lane] = torque[lane] = 0.0;
    mass[lane] = inertia[lane] = 1.0;
    com_offset[lane] = 0.0;
    payload_time[lane] = -1.0;
    payload_mass[lane] = payload_inertia[lane] = 0.0;
    viscous[lane] = coulomb[lane] = 0.0;
    smoothing[lane] = 1.0;
    amplitude[lane] = 0.0;
    cos_forward[lane] = cos_rotation[lane] = 1.0;
    sin_forward[lane] = sin_rotation[lane] = 0.0;
    trig[lane] = nullptr;
    v_sum[lane] = omega_sum[lane] = 0.0;
  }
}

void PlantBatch::set_lane(int lane, const RobotParams& params, const DisturbancePhases& phases,
                          const RobotState& state, const Vec2& tau,
                          const DisturbanceTrig* lane_trig) {
  x[lane] = state.x;
  y[lane] = state.y;
  theta[lane] = state.theta;
  v[lane] = state.v;
  omega[lane] = state.omega;
  // As plant.cpp's derivative: the body force and torque of the held wheel torques.
  const double r = params.wheel_radius;
  force[lane] = (tau.x() + tau.y()) / r;
  torque[lane] = params.half_track * (tau.x() - tau.y()) / r;
  mass[lane] = params.mass;
  inertia[lane] = params.inertia;
  com_offset[lane] = params.com_offset;
  payload_time[lane] = params.payload.time;
  payload_mass[lane] = params.payload.mass;
  payload_inertia[lane] = params.payload.inertia;
  viscous[lane] = params.friction.viscous;
  coulomb[lane] = params.friction.coulomb;
  smoothing[lane] = params.friction.coulomb_smoothing;
  amplitude[lane] = params.disturbance.amplitude;
  cos_forward[lane] = phases.cos_forward;
  sin_forward[lane] = phases.sin_forward;
  cos_rotation[lane] = phases.cos_rotation;
  sin_rotation[lane] = phases.sin_rotation;
  trig[lane] = params.disturbance.amplitude == 0.0 ? nullptr : lane_trig;
  v_sum[lane] = omega_sum[lane] = 0.0;
}

RobotState PlantBatch::state(int lane) const {
  return RobotState{x[lane], y[lane], theta[lane], v[lane], omega[lane]};
}

void rk4_substeps(PlantBatch& batch, double t_s, double dt_s, int substeps, const char* isa) {
  if (!isa) {
    kernels().substeps(batch, t_s, dt_s, substeps);
    return;
  }
  for (const Kernels& k : kAllKernels) {
    if (std::string_view(k.isa) == isa && supported(k)) {
      k.substeps(batch, t_s, dt_s, substeps);
      return;
    }
  }
  throw std::invalid_argument(std::string("rk4_substeps: instruction set '") + isa +
                              "' is not available on this CPU");
}

void batch_sin_cos(std::span<const double> x, std::span<double> sin_out,
                   std::span<double> cos_out) {
  by_chunks(x, [&](const double* in, std::size_t i, std::size_t n) {
    double s[kPlantLanes], c[kPlantLanes];
    kernels().sin_cos(in, s, c);
    std::memcpy(sin_out.data() + i, s, n * sizeof(double));
    std::memcpy(cos_out.data() + i, c, n * sizeof(double));
  });
}

void batch_tanh(std::span<const double> x, std::span<double> out) {
  by_chunks(x, [&](const double* in, std::size_t i, std::size_t n) {
    double t[kPlantLanes];
    kernels().tanh(in, t);
    std::memcpy(out.data() + i, t, n * sizeof(double));
  });
}

const char* plant_batch_isa() {
  return kernels().isa;
}

std::vector<std::string> plant_batch_isas() {
  std::vector<std::string> isas;
  for (const Kernels& k : kAllKernels) {
    if (supported(k)) isas.emplace_back(k.isa);
  }
  return isas;
}

}  // namespace fleetform::model
