#pragma once
// The instruction set of the vectorised kernels (the batched plant, model/plant_batch.hpp, and
// the batched neural network, control/neural_net_batch.hpp): every kernel is compiled for SSE2,
// AVX2 and AVX-512F and one level is chosen for the whole process, once. By default that is the
// widest the CPU has; the environment variable FLEETFORM_SIMD=scalar|sse2|avx2|avx512 forces one
// (docs/benchmarks.md). The three vector levels give the same bits (no kernel contracts a * b + c
// into an FMA); `scalar` makes the engine use the per-robot reference code instead
// (model::rk4_step and control::TwoLayerNet), which agrees with the kernels to round-off.
#include <array>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "fleetform/common/named_enum.hpp"

namespace fleetform {

enum class SimdLevel { scalar, sse2, avx2, avx512 };

template <>
struct EnumNames<SimdLevel> {
  static constexpr std::array values = {std::pair{SimdLevel::scalar, std::string_view("scalar")},
                                        std::pair{SimdLevel::sse2, std::string_view("sse2")},
                                        std::pair{SimdLevel::avx2, std::string_view("avx2")},
                                        std::pair{SimdLevel::avx512, std::string_view("avx512")}};
};

/// Whether this CPU can run the kernels at `level` (scalar and SSE2 always: x86-64's baseline).
bool simd_supported(SimdLevel level);
/// Every level this CPU can run, scalar first, widest last.
std::vector<SimdLevel> supported_simd_levels();
/// The widest level this CPU has.
SimdLevel widest_simd_level();

/// The level FLEETFORM_SIMD asks for (`text`: its value, null when it is not set): the widest
/// level when unset. @throws std::invalid_argument naming FLEETFORM_SIMD for an unknown value or
/// a level this CPU lacks (the message lists the ones it has).
SimdLevel parse_simd_level(const char* text);

/// The level in force for this process: FLEETFORM_SIMD read at the first call (and only then).
/// @throws std::invalid_argument, at this and every later call, when FLEETFORM_SIMD is invalid
/// (see parse_simd_level); the engine calls it when a Simulation is built.
SimdLevel simd_level();

}  // namespace fleetform
