#pragma once
// The vector type and elementary functions of the vectorised kernels (model/plant_batch.cpp,
// control/neural_net_batch.cpp): GCC vector extensions over 8 doubles, compiled by each kernel for
// SSE2, AVX2 and AVX-512F (every function is always inlined into the kernel's entry point, whose
// target attribute then decides the instructions). No a * b + c here may be contracted into an
// FMA, so the bits are the same at every level; the AVX-512F entry points switch contraction off.
// Private header of the library: included only by kernel sources.
#include <cstdint>
#include <cstring>

// 64-byte vectors are passed in registers only inside the (always inlined) kernels; the ABI
// note GCC gives for them does not apply to a private header of always-inlined functions.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace fleetform::simd {

inline constexpr int kLanes = 8;
using vd = double __attribute__((vector_size(64)));
using vu = std::uint64_t __attribute__((vector_size(64)));

#define FLEETFORM_INLINE inline __attribute__((always_inline))

FLEETFORM_INLINE vd load(const double* p) {
  vd v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
FLEETFORM_INLINE void store(double* p, const vd& v) {
  std::memcpy(p, &v, sizeof v);
}
FLEETFORM_INLINE vd splat(double a) {
  return vd{a, a, a, a, a, a, a, a};
}
FLEETFORM_INLINE vd as_double(const vu& u) {
  return reinterpret_cast<const vd&>(u);
}
FLEETFORM_INLINE vu as_bits(const vd& d) {
  return reinterpret_cast<const vu&>(d);
}

inline constexpr std::uint64_t kSignBit = 0x8000000000000000ULL;
// Adding 1.5 * 2^52 rounds |v| < 2^51 to the nearest integer (ties to even) and leaves that
// integer in the low bits of the sum's mantissa.
inline constexpr double kRoundMagic = 0x1.8p52;

FLEETFORM_INLINE vd abs_v(const vd& x) {
  return as_double(as_bits(x) & ~kSignBit);
}

/// Square roots lane by lane (correctly rounded, as std::sqrt).
FLEETFORM_INLINE vd sqrt_v(const vd& x) {
  vd out;
  for (int i = 0; i < kLanes; ++i) out[i] = __builtin_sqrt(x[i]);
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
struct Ln2Reduced {
  vd shifted, r;
};
FLEETFORM_INLINE Ln2Reduced reduce_ln2(const vd& y) {
  Ln2Reduced out;
  out.shifted = y * splat(kInvLn2) + splat(kRoundMagic);
  const vd k = out.shifted - splat(kRoundMagic);
  out.r = (y - k * splat(kLn2Part1)) - k * splat(kLn2Part2);
  return out;
}
/// expm1 r for |r| <= ln 2 / 2.
FLEETFORM_INLINE vd expm1_reduced(const vd& r) {
  vd p = splat(inverse_factorial(14));
  p = p * r + splat(inverse_factorial(13));
  p = p * r + splat(inverse_factorial(12));
  p = p * r + splat(inverse_factorial(11));
  p = p * r + splat(inverse_factorial(10));
  p = p * r + splat(inverse_factorial(9));
  p = p * r + splat(inverse_factorial(8));
  p = p * r + splat(inverse_factorial(7));
  p = p * r + splat(inverse_factorial(6));
  p = p * r + splat(inverse_factorial(5));
  p = p * r + splat(inverse_factorial(4));
  p = p * r + splat(inverse_factorial(3));
  p = p * r + splat(inverse_factorial(2));
  return r + (r * r) * p;
}
/// 2^k of a reduction (k = bits(shifted) - bits(magic) for |k| < 2^51); valid for -1022 <= k <=
/// 1023, garbage beyond.
FLEETFORM_INLINE vd pow2_of(const Ln2Reduced& reduced) {
  const vu k_bits = as_bits(reduced.shifted) - as_bits(splat(kRoundMagic));
  return as_double((k_bits + 1023u) << 52);
}

/// The logistic function 1 / (1 + e^-z), e^-z as 2^k (1 + expm1 r) within about an ulp. -z is
/// clamped to [-708, 708], where 2^k is a normal number: beyond, the C library's e^-z is either
/// so small that 1 + e^-z rounds to 1 (sigma = 1 both ways) or the logistic is below 1e-307
/// either way. NaN stays NaN.
FLEETFORM_INLINE vd logistic_v(const vd& z) {
  vd y = -z;
  y = y > splat(708.0) ? splat(708.0) : y;
  y = y < splat(-708.0) ? splat(-708.0) : y;
  const Ln2Reduced reduced = reduce_ln2(y);
  const vd e = pow2_of(reduced) * (splat(1.0) + expm1_reduced(reduced.r));
  return splat(1.0) / (splat(1.0) + e);
}

}  // namespace fleetform::simd
