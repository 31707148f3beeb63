// The arc kernels of the ray fans, vectorised over the candidates (fan_kernels.hpp).
#include "world/fan_kernels.hpp"

#include <cmath>

#include "common/simd_vector.hpp"

namespace fleetform::world::detail {

namespace {

using simd::as_bits;
using simd::as_double;
using simd::bits_t;
using simd::lanes_of;
using simd::splat;

/// A comparison's lanes (all ones or zeros) as the unsigned bits of V.
template <class V, class M>
FLEETFORM_INLINE bits_t<V> bits_of(const M& mask) {
  return reinterpret_cast<const bits_t<V>&>(mask);
}
/// yes where the mask's lane is set, no elsewhere.
template <class V, class M>
FLEETFORM_INLINE V select(const M& mask, const V& yes, const V& no) {
  const bits_t<V> m = bits_of<V>(mask);
  return as_double<V>((m & as_bits(yes)) | (~m & as_bits(no)));
}
template <class V>
FLEETFORM_INLINE V max_v(const V& a, const V& b) {
  return a > b ? a : b;
}
template <class V>
FLEETFORM_INLINE V min_v(const V& a, const V& b) {
  return a < b ? a : b;
}

/// IEEE square roots of every lane (correctly rounded, as std::sqrt) in one instruction: GCC
/// keeps simd::sqrt_v's lane-by-lane __builtin_sqrt scalar for errno, and the intrinsics refuse
/// to inline into these templates (which have no target of their own), so the instruction is
/// written out; each width is instantiated only in the entry point of its instruction set.
/// Clang (the sanitizer build) rejects these operand sizes outside a target function and gets
/// the lane-by-lane roots: the same bits, only slower.
#if defined(__clang__)
template <class V>
FLEETFORM_INLINE V sqrt_lanes(V x) {
  return simd::sqrt_v(x);
}
#else
FLEETFORM_INLINE simd::vd2 sqrt_lanes(simd::vd2 x) {
  simd::vd2 r;
  asm("sqrtpd %1, %0" : "=x"(r) : "x"(x));
  return r;
}
FLEETFORM_INLINE simd::vd4 sqrt_lanes(simd::vd4 x) {
  simd::vd4 r;
  asm("vsqrtpd %1, %0" : "=x"(r) : "x"(x));
  return r;
}
FLEETFORM_INLINE simd::vd8 sqrt_lanes(simd::vd8 x) {
  simd::vd8 r;
  asm("vsqrtpd %1, %0" : "=v"(r) : "v"(x));
  return r;
}
#endif

/// fast_atan2 (fast_angle.hpp) lane by lane: the same polynomial and octant symmetries.
template <class V>
FLEETFORM_INLINE V atan2_v(const V& y, const V& x) {
  const V ax = simd::abs_v(x), ay = simd::abs_v(y);
  const V hi = max_v(ax, ay), lo = min_v(ax, ay);
  const auto positive = hi > splat<V>(0.0);
  const V t = select<V>(positive, lo / select<V>(positive, hi, splat<V>(1.0)), splat<V>(0.0));
  const V z = t * t;
  V a = splat<V>(-0.004054564369805516);
  a = a * z + splat<V>(0.021862954682443106);
  a = a * z - splat<V>(0.05591233603683468);
  a = a * z + splat<V>(0.09642199428563607);
  a = a * z - splat<V>(0.139086311830167);
  a = a * z + splat<V>(0.19946566230450888);
  a = a * z - splat<V>(0.33329860873496403);
  a = a * z + splat<V>(0.9999993356214708);
  a *= t;
  a = select<V>(ay > ax, splat<V>(0.5 * kPi) - a, a);
  a = select<V>(x < splat<V>(0.0), splat<V>(kPi) - a, a);
  return as_double<V>((as_bits(a) & ~simd::kSignBit) | (as_bits(y) & simd::kSignBit));
}

/// x rounded down / up to an integer, for |x| < 2^51 (the candidates' beam numbers are clamped
/// to [-1, beams] first): the nearest integer from kRoundMagic, corrected by one where it lies
/// on the wrong side.
template <class V>
FLEETFORM_INLINE V floor_v(const V& x) {
  const V r = (x + splat<V>(simd::kRoundMagic)) - splat<V>(simd::kRoundMagic);
  return select<V>(r > x, r - splat<V>(1.0), r);
}
template <class V>
FLEETFORM_INLINE V ceil_v(const V& x) {
  const V r = (x + splat<V>(simd::kRoundMagic)) - splat<V>(simd::kRoundMagic);
  return select<V>(r < x, r + splat<V>(1.0), r);
}

/// The arc [start, start + width] of lanes [i, i + lanes) as beams (for_each_beam_in_arc's
/// rule: widened by 1e-9 rad each side, the part past 2 pi from the first beam wrapping to the
/// first beams); `every` lanes meet every beam, lanes outside `reach` none.
template <class V>
FLEETFORM_INLINE void store_beams(const FanFrame& f, FanCandidates& c, std::size_t i, V start,
                                  const V& width, bits_t<V> every, const bits_t<V>& reach,
                                  const V& near) {
  const double two_pi = 2.0 * kPi;
  V a0 = start - splat<V>(f.first_rad) - splat<V>(1e-9);
  // start >= -3 pi - 2e-6 (an angle minus at most two half-turns and the margins), first < 2 pi.
  for (int n = 0; n < 3; ++n) a0 = select<V>(a0 < splat<V>(0.0), a0 + splat<V>(two_pi), a0);
  a0 = select<V>(a0 >= splat<V>(two_pi), a0 - splat<V>(two_pi), a0);
  // A wide arc, or one whose start is not in [0, 2 pi) after that (not finite): every beam.
  every |= ~bits_of<V>((a0 >= splat<V>(0.0)) & (a0 < splat<V>(two_pi))) |
           bits_of<V>(width >= splat<V>(two_pi - 1e-9));
  const V w = width + splat<V>(2e-9);
  const V inc = splat<V>(f.increment_rad), last_beam = splat<V>(f.beams - 1.0);
  const V lo = a0 / inc, hi = (a0 + w) / inc, hi_wrap = (a0 - splat<V>(two_pi) + w) / inc;
  // NaN-free clamps into [-1, beams]: a comparison with NaN picks the bound.
  auto clamp = [&](const V& x, const V& low, const V& high) {
    const V y = select<V>(x > low, x, low);
    return select<V>(y < high, y, high);
  };
  V first = ceil_v(clamp(lo, splat<V>(0.0), splat<V>(f.beams)));
  V last = floor_v(clamp(hi, splat<V>(-1.0), last_beam));
  V wrap_end = min_v(floor_v(clamp(hi_wrap, splat<V>(-1.0), last_beam)), first - splat<V>(1.0));
  first = select<V>(every, splat<V>(0.0), first);
  last = select<V>(every, last_beam, last);
  wrap_end = select<V>(every, splat<V>(-1.0), wrap_end);
  last = select<V>(reach, last, splat<V>(-1.0));
  wrap_end = select<V>(reach, wrap_end, splat<V>(-1.0));
  simd::store(c.first.data() + i, first);
  simd::store(c.last.data() + i, last);
  simd::store(c.wrap_end.data() + i, wrap_end);
  simd::store(c.near_m.data() + i, near);
}

// Lower bound on the distance of a primitive whose nearest point is `gap` away (near_bound of
// ray_fan.cpp).
template <class V>
FLEETFORM_INLINE V near_bound_v(const V& gap, const V& r) {
  return (gap - r) - splat<V>(1e-6) * (gap + r);
}

/// disc_arc (ray_fan.cpp) over lanes.
template <class V>
FLEETFORM_INLINE void disc_body(const FanFrame& f, FanCandidates& c) {
  for (std::size_t i = 0; i < c.size; i += lanes_of<V>) {
    const V r = simd::load<V>(c.radius.data() + i);
    const V vx = simd::load<V>(c.ax.data() + i) - splat<V>(f.ox);
    const V vy = simd::load<V>(c.ay.data() + i) - splat<V>(f.oy);
    const V dist2 = vx * vx + vy * vy;
    const V reach = splat<V>(f.range_m) + r;
    const V dist = sqrt_lanes(dist2);
    const bits_t<V> in_reach = ~bits_of<V>(dist2 > reach * reach * splat<V>(1.0 + 1e-9)) &
                               ~bits_of<V>(dist - r > splat<V>(f.range_m));
    const bits_t<V> inside = bits_of<V>(dist <= r);
    const V half =
        atan2_v(r, sqrt_lanes(max_v(splat<V>(0.0), dist2 - r * r))) + splat<V>(kArcMargin_rad);
    store_beams<V>(f, c, i, atan2_v(vy, vx) - half, half + half, inside, in_reach,
                   near_bound_v(dist, r));
  }
}

/// capsule_arc (ray_fan.cpp) over lanes, closest_on_segment included.
template <class V>
FLEETFORM_INLINE void segment_body(const FanFrame& f, FanCandidates& c) {
  const V zero = splat<V>(0.0), one = splat<V>(1.0);
  for (std::size_t i = 0; i < c.size; i += lanes_of<V>) {
    const V r = simd::load<V>(c.radius.data() + i);
    const V vax = simd::load<V>(c.ax.data() + i) - splat<V>(f.ox);
    const V vay = simd::load<V>(c.ay.data() + i) - splat<V>(f.oy);
    const V vbx = simd::load<V>(c.bx.data() + i) - splat<V>(f.ox);
    const V vby = simd::load<V>(c.by.data() + i) - splat<V>(f.oy);
    // The point of [a, b] nearest to o, relative to o: a + s (b - a), s = clamp((o - a).(b - a)
    // / |b - a|^2, 0, 1), a for a zero-length segment.
    const V ex = vbx - vax, ey = vby - vay;
    const V len2 = ex * ex + ey * ey;
    const auto degenerate = len2 == zero;
    V s = (-(vax * ex + vay * ey)) / select<V>(degenerate, one, len2);
    s = select<V>(degenerate, zero, min_v(max_v(s, zero), one));
    const V qx = vax + s * ex, qy = vay + s * ey;
    const V gap = sqrt_lanes(qx * qx + qy * qy);
    const bits_t<V> in_reach = ~bits_of<V>(gap - r > splat<V>(f.range_m));
    const V sum1 = simd::abs_v(vax) + simd::abs_v(vay) + simd::abs_v(vbx) + simd::abs_v(vby);
    const bits_t<V> on = bits_of<V>(gap <= splat<V>(1e-9) * sum1);
    const V cross = vax * vby - vay * vbx;
    const V between = atan2_v(simd::abs_v(cross), vax * vbx + vay * vby);
    const V ang_a = atan2_v(vay, vax);
    const V start = select<V>(cross >= zero, ang_a, ang_a - between);
    const V side = select<V>(r >= gap, splat<V>(kPi),
                             atan2_v(r, sqrt_lanes(max_v(zero, (gap - r) * (gap + r)))));
    const V widen = splat<V>(kArcMargin_rad) + select<V>(r > zero, side, zero);
    store_beams<V>(f, c, i, start - widen, between + (widen + widen), on, in_reach,
                   near_bound_v(gap, r));
  }
}

/// The outer wall's distance along every beam (World::raycast's: per axis the side the beam
/// heads to, (side - o) / d, the nearer of the two axes), lanes of beams at once: the same
/// divisions and the same comparisons as the scalar code, so the same bits.
template <class V>
FLEETFORM_INLINE void bounds_body(const BoundsFrame& f, const double* xy, double* out,
                                  std::size_t n) {
  const V zero = splat<V>(0.0), none = splat<V>(kNoHit);
  std::size_t k = 0;
  for (; k + lanes_of<V> <= n; k += lanes_of<V>) {
    V dx, dy;
    for (int l = 0; l < lanes_of<V>; ++l) {
      dx[l] = xy[2 * (k + l)];
      dy[l] = xy[2 * (k + l) + 1];
    }
    const V tx = select<V>(dx > zero, (splat<V>(f.max_x) - splat<V>(f.ox)) / dx,
                           select<V>(dx < zero, (splat<V>(f.min_x) - splat<V>(f.ox)) / dx, none));
    const V ty = select<V>(dy > zero, (splat<V>(f.max_y) - splat<V>(f.oy)) / dy,
                           select<V>(dy < zero, (splat<V>(f.min_y) - splat<V>(f.oy)) / dy, none));
    simd::store(out + k, select<V>(ty < tx, ty, tx));
  }
  for (; k < n; ++k) out[k] = bounds_distance(f, xy[2 * k], xy[2 * k + 1]);
}

// One entry point per instruction set; `flatten` inlines the whole kernel into each.
__attribute__((flatten)) void disc_sse2(const FanFrame& f, FanCandidates& c) {
  disc_body<simd::vd2>(f, c);
}
__attribute__((flatten)) void segment_sse2(const FanFrame& f, FanCandidates& c) {
  segment_body<simd::vd2>(f, c);
}
__attribute__((target("avx2"), flatten)) void disc_avx2(const FanFrame& f, FanCandidates& c) {
  disc_body<simd::vd4>(f, c);
}
__attribute__((target("avx2"), flatten)) void segment_avx2(const FanFrame& f, FanCandidates& c) {
  segment_body<simd::vd4>(f, c);
}
// AVX-512F has FMA instructions: contraction is switched off so that the bits stay those of SSE2.
__attribute__((target("avx512f"), optimize("fp-contract=off"), flatten)) void disc_avx512(
    const FanFrame& f, FanCandidates& c) {
  disc_body<simd::vd8>(f, c);
}
__attribute__((target("avx512f"), optimize("fp-contract=off"), flatten)) void segment_avx512(
    const FanFrame& f, FanCandidates& c) {
  segment_body<simd::vd8>(f, c);
}

__attribute__((flatten)) void bounds_sse2(const BoundsFrame& f, const double* xy, double* out,
                                          std::size_t n) {
  bounds_body<simd::vd2>(f, xy, out, n);
}
__attribute__((target("avx2"), flatten)) void bounds_avx2(const BoundsFrame& f, const double* xy,
                                                          double* out, std::size_t n) {
  bounds_body<simd::vd4>(f, xy, out, n);
}
__attribute__((target("avx512f"), optimize("fp-contract=off"), flatten)) void bounds_avx512(
    const BoundsFrame& f, const double* xy, double* out, std::size_t n) {
  bounds_body<simd::vd8>(f, xy, out, n);
}

}  // namespace

void bounds_beams(SimdLevel level, const BoundsFrame& frame, std::span<const Vec2> directions,
                  std::span<double> out) {
  const double* xy = directions.data()->data();
  switch (level) {
    case SimdLevel::avx512:
      return bounds_avx512(frame, xy, out.data(), out.size());
    case SimdLevel::avx2:
      return bounds_avx2(frame, xy, out.data(), out.size());
    default:
      return bounds_sse2(frame, xy, out.data(), out.size());
  }
}

FanFrame make_frame(const RayFan& fan) {
  const double two_pi = 2.0 * kPi;
  FanFrame f;
  f.ox = fan.origin.x();
  f.oy = fan.origin.y();
  f.range_m = fan.max_range_m;
  double first = std::fmod(fan.first_angle_rad, two_pi);  // exact
  if (first < 0.0) first += two_pi;
  if (!(first < two_pi)) first = 0.0;  // -tiny + 2 pi rounded up to 2 pi (or not finite)
  f.first_rad = first;
  f.increment_rad = fan.increment_rad;
  f.beams = fan.beams;
  return f;
}

void disc_beams(SimdLevel level, const FanFrame& frame, FanCandidates& discs) {
  switch (level) {
    case SimdLevel::avx512:
      return disc_avx512(frame, discs);
    case SimdLevel::avx2:
      return disc_avx2(frame, discs);
    default:
      return disc_sse2(frame, discs);
  }
}

void segment_beams(SimdLevel level, const FanFrame& frame, FanCandidates& segments) {
  switch (level) {
    case SimdLevel::avx512:
      return segment_avx512(frame, segments);
    case SimdLevel::avx2:
      return segment_avx2(frame, segments);
    default:
      return segment_sse2(frame, segments);
  }
}

}  // namespace fleetform::world::detail
