#pragma once
// A fast standard normal draw (Marsaglia and Tsang's ziggurat, 2000, with 256 layers) for the
// hot paths that draw one Gaussian per item (the lidar's range noise): about one 64-bit engine
// output and a few multiplications per draw, against a logarithm, a square root and a sine and
// cosine per pair for Rng::normal's Box-Muller. It is a different sequence from Rng::normal's for
// the same seed, still seeded and the same on every run.
#include "fleetform/common/rng.hpp"

namespace fleetform {

/// A standard normal draw from rng (ziggurat). 98.5 % of the draws use one rng.bits(); the rest
/// take one or two uniforms more (the wedges) or a few (the tail beyond 3.654). Nothing here
/// throws or allocates (the tables are built once, on the first call).
double ziggurat_normal(Rng& rng);

}  // namespace fleetform
