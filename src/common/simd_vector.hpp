#pragma once
// The vector types and elementary functions of the vectorised kernels (model/plant_batch.cpp,
// control/neural_net_batch.cpp). A batch has kLanes = 8 lanes; a kernel body is a template over
// the GCC vector type V of its instruction set's registers (vd2 for SSE2, vd4 for AVX2, vd8 for
// AVX-512F) and is run on lanes [lane0, lane0 + lanes_of<V>) of every array, once per chunk of
// the batch. (It was once written for 8-double vectors at every level: where the target has no
// 64-byte registers GCC keeps such a vector in memory, copies loop-carried values through the
// stack piece by piece and lowers comparisons to eight scalar compares and branches, which made
// the SSE2 and AVX2 kernels several times slower than the AVX-512F one.) Every operation is lane
// by lane, so the chunking changes no bit. Every function is always inlined into the kernel's
// entry point, whose target attribute decides the instructions. No a * b + c here may be
// contracted into an FMA, so the bits are the same at every level; the AVX-512F entry points
// switch contraction off.
// Private header of the library: included only by kernel sources.
#include <cstdint>
#include <cstring>

// 64-byte vectors are passed in registers only inside the (always inlined) kernels; the ABI
// note GCC gives for them does not apply to a private header of always-inlined functions.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace fleetform::simd {

inline constexpr int kLanes = 8;
using vd2 = double __attribute__((vector_size(16)));
using vd4 = double __attribute__((vector_size(32)));
using vd8 = double __attribute__((vector_size(64)));
using vu2 = std::uint64_t __attribute__((vector_size(16)));
using vu4 = std::uint64_t __attribute__((vector_size(32)));
using vu8 = std::uint64_t __attribute__((vector_size(64)));

template <class V>
struct BitsOf;
template <>
struct BitsOf<vd2> {
  using type = vu2;
};
template <>
struct BitsOf<vd4> {
  using type = vu4;
};
template <>
struct BitsOf<vd8> {
  using type = vu8;
};
/// The unsigned 64-bit integer vector of the size of V (bit patterns and lane masks).
template <class V>
using bits_t = typename BitsOf<V>::type;
/// Lanes of a vector type.
template <class V>
inline constexpr int lanes_of = static_cast<int>(sizeof(V) / sizeof(double));

#define FLEETFORM_INLINE inline __attribute__((always_inline))

template <class V>
FLEETFORM_INLINE V load(const double* p) {
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <class V>
FLEETFORM_INLINE void store(double* p, const V& v) {
  std::memcpy(p, &v, sizeof v);
}
template <class V>
FLEETFORM_INLINE V splat(double a) {
  return a - V{};  // a - (+0) is a for every a, -0 included
}
template <class V>
FLEETFORM_INLINE V as_double(const bits_t<V>& u) {
  return reinterpret_cast<const V&>(u);
}
template <class V>
FLEETFORM_INLINE bits_t<V> as_bits(const V& d) {
  return reinterpret_cast<const bits_t<V>&>(d);
}
/// Whether any / every lane of a comparison's mask is set.
template <class M>
FLEETFORM_INLINE bool any_lane(const M& mask) {
  bool any = false;
  for (std::size_t i = 0; i < sizeof(M) / sizeof(mask[0]); ++i) any = any || mask[i] != 0;
  return any;
}
template <class M>
FLEETFORM_INLINE bool all_lanes(const M& mask) {
  bool all = true;
  for (std::size_t i = 0; i < sizeof(M) / sizeof(mask[0]); ++i) all = all && mask[i] != 0;
  return all;
}

inline constexpr std::uint64_t kSignBit = 0x8000000000000000ULL;
// Adding 1.5 * 2^52 rounds |v| < 2^51 to the nearest integer (ties to even) and leaves that
// integer in the low bits of the sum's mantissa.
inline constexpr double kRoundMagic = 0x1.8p52;

template <class V>
FLEETFORM_INLINE V abs_v(const V& x) {
  return as_double<V>(as_bits(x) & ~kSignBit);
}

/// Square roots lane by lane (correctly rounded, as std::sqrt).
template <class V>
FLEETFORM_INLINE V sqrt_v(const V& x) {
  V out;
  for (int i = 0; i < lanes_of<V>; ++i) out[i] = __builtin_sqrt(x[i]);
  return out;
}

constexpr double inverse_factorial(int n) {
  double f = 1.0;
  for (int k = 2; k <= n; ++k) f *= k;
  return 1.0 / f;
}

// ---- exp and expm1 ---------------------------------------------------------------------------
// y = k ln 2 + r with |r| <= ln 2 / 2 (Cody-Waite: ln 2 in two parts), expm1 r by its Taylor
// polynomial to r^14 (truncation < 1e-18 relative), 2^k from its exponent bits.
inline constexpr double kInvLn2 = 0x1.71547652b82fep+0;
inline constexpr double kLn2Part1 = 0x1.62e42feep-1;
inline constexpr double kLn2Part2 = 0x1.a39ef35793c76p-33;

/// The reduction of y: `shifted` holds k (as kRoundMagic + k), r the rest.
template <class V>
struct Ln2Reduced {
  V shifted, r;
};
template <class V>
FLEETFORM_INLINE Ln2Reduced<V> reduce_ln2(const V& y) {
  Ln2Reduced<V> out;
  out.shifted = y * splat<V>(kInvLn2) + splat<V>(kRoundMagic);
  const V k = out.shifted - splat<V>(kRoundMagic);
  out.r = (y - k * splat<V>(kLn2Part1)) - k * splat<V>(kLn2Part2);
  return out;
}
/// expm1 r for |r| <= ln 2 / 2.
template <class V>
FLEETFORM_INLINE V expm1_reduced(const V& r) {
  V p = splat<V>(inverse_factorial(14));
  p = p * r + splat<V>(inverse_factorial(13));
  p = p * r + splat<V>(inverse_factorial(12));
  p = p * r + splat<V>(inverse_factorial(11));
  p = p * r + splat<V>(inverse_factorial(10));
  p = p * r + splat<V>(inverse_factorial(9));
  p = p * r + splat<V>(inverse_factorial(8));
  p = p * r + splat<V>(inverse_factorial(7));
  p = p * r + splat<V>(inverse_factorial(6));
  p = p * r + splat<V>(inverse_factorial(5));
  p = p * r + splat<V>(inverse_factorial(4));
  p = p * r + splat<V>(inverse_factorial(3));
  p = p * r + splat<V>(inverse_factorial(2));
  return r + (r * r) * p;
}
/// 2^k of a reduction (k = bits(shifted) - bits(magic) for |k| < 2^51); valid for -1022 <= k <=
/// 1023, garbage beyond.
template <class V>
FLEETFORM_INLINE V pow2_of(const Ln2Reduced<V>& reduced) {
  const bits_t<V> k_bits = as_bits(reduced.shifted) - as_bits(splat<V>(kRoundMagic));
  return as_double<V>((k_bits + 1023u) << 52);
}

/// The logistic function 1 / (1 + e^-z), e^-z as 2^k (1 + expm1 r) within about an ulp. -z is
/// clamped to [-708, 708], where 2^k is a normal number: beyond, the C library's e^-z is either
/// so small that 1 + e^-z rounds to 1 (sigma = 1 both ways) or the logistic is below 1e-307
/// either way. NaN stays NaN.
template <class V>
FLEETFORM_INLINE V logistic_v(const V& z) {
  V y = -z;
  y = y > splat<V>(708.0) ? splat<V>(708.0) : y;
  y = y < splat<V>(-708.0) ? splat<V>(-708.0) : y;
  const Ln2Reduced<V> reduced = reduce_ln2(y);
  const V e = pow2_of(reduced) * (splat<V>(1.0) + expm1_reduced(reduced.r));
  return splat<V>(1.0) / (splat<V>(1.0) + e);
}

}  // namespace fleetform::simd
