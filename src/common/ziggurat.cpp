// The ziggurat of Marsaglia and Tsang (2000, "The Ziggurat Method for Generating Random
// Variables"), in the form of Doornik (2005, "An improved ziggurat method to generate normal
// random samples"): 256 layers of equal area V under f(x) = exp(-x^2 / 2), the base layer
// together with the tail beyond R.
#include "fleetform/common/ziggurat.hpp"

#include <array>
#include <cmath>
#include <cstdint>

namespace fleetform {

namespace {

constexpr int kLayers = 256;
constexpr double kR = 3.6541528853610088;  // the start of the tail
constexpr double kV = 0.00492867323399;    // each layer's area (the base: with the tail)

struct Tables {
  // x[i]: the right edge of layer i (x[0] = V / f(R), the base layer's virtual width;
  // x[1] = R; x[256] = 0); f[i] = f(x[i]).
  std::array<double, kLayers + 1> x{}, f{};
  Tables() {
    x[0] = kV / std::exp(-0.5 * kR * kR);
    x[1] = kR;
    // Layer i spans [f(x[i]), f(x[i + 1])] in height with area x[i] (f(x[i + 1]) - f(x[i])) = V.
    for (int i = 1; i < kLayers - 1; ++i) {
      x[i + 1] = std::sqrt(-2.0 * std::log(kV / x[i] + std::exp(-0.5 * x[i] * x[i])));
    }
    x[kLayers] = 0.0;
    for (int i = 0; i <= kLayers; ++i) f[i] = std::exp(-0.5 * x[i] * x[i]);
  }
};

const Tables& tables() {
  static const Tables t;
  return t;
}

// Uniform in (0, 1), never 0: the logarithms of the tail need it.
double open_uniform(Rng& rng) {
  return (static_cast<double>(static_cast<std::int64_t>(rng.bits() >> 11)) + 0.5) * 0x1.0p-53;
}

// The tail beyond R (Marsaglia's method): x = -ln(u1) / R, accepted when -2 ln(u2) >= x^2.
double tail(Rng& rng, bool negative) {
  double x = 0.0, y = 0.0;
  do {
    x = std::log(open_uniform(rng)) / kR;
    y = std::log(open_uniform(rng));
  } while (-2.0 * y < x * x);
  return negative ? x - kR : kR - x;
}

}  // namespace

double ziggurat_normal(Rng& rng) {
  const Tables& t = tables();
  while (true) {
    const std::uint64_t bits = rng.bits();
    // The low 8 bits pick the layer, the top 53 (independent of them) a point across it:
    // u uniform in (-1, 1).
    const int i = static_cast<int>(bits & 0xFF);
    // (Converted through int64, exact below 2^53 and cheaper than an unsigned 64-bit conversion.)
    const double u =
        (static_cast<double>(static_cast<std::int64_t>(bits >> 11)) + 0.5) * 0x1.0p-52 - 1.0;
    const double x = u * t.x[i];
    // Inside the rectangle under the layer above: accepted at once (the common case).
    if (std::abs(x) < t.x[i + 1]) return x;
    if (i == 0) return tail(rng, u < 0.0);
    // In the wedge between the rectangle and the curve: accepted under f.
    if (t.f[i + 1] + (t.f[i] - t.f[i + 1]) * rng.uniform() < std::exp(-0.5 * x * x)) return x;
  }
}

}  // namespace fleetform
