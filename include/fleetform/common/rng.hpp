#pragma once
// Seeded random numbers with the same sequence on every platform: the distributions of <random>
// are implementation-defined, so uniform and normal draws are computed here from mt19937_64 bits.
#include <cstdint>
#include <random>

namespace fleetform {

// Nothing here throws or allocates.
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 1) : engine_(seed) {}

  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi). @pre lo <= hi (lo == hi gives lo).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal (Box-Muller, both values used).
  double normal();
  /// N(mean, stddev^2). @pre stddev >= 0.
  double normal(double mean, double stddev) { return mean + stddev * normal(); }
  /// 64 raw bits of the engine.
  std::uint64_t bits() { return engine_(); }

  /// Derives an independent stream for a sub-component (e.g. robot k's sensor) from a seed
  /// (splitmix64 of seed and stream; any values).
  static std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream);

 private:
  std::mt19937_64 engine_;
  double cached_normal_ = 0.0;
  bool has_cached_normal_ = false;
};

}  // namespace fleetform
