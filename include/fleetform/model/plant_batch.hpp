#pragma once
// The plants of up to kPlantLanes robots stepped together (docs/benchmarks.md): the same reduced
// Euler-Lagrange dynamics and classical RK4 as model::rk4_step (plant.hpp), laid out as a
// structure of arrays so that every operation acts on all lanes at once, with vectorised sin, cos
// and tanh (own polynomial kernels, accurate to a few ulp) and the divisions in vector registers.
// The kernel is compiled for SSE2, AVX2 and AVX-512 and the level in force (common/simd.hpp: the
// widest the CPU has, or the one FLEETFORM_SIMD names) is chosen at run time; none of them
// contracts a * b + c into an FMA, so every CPU gives the same bits.
//
// NOT bit-identical to rk4_step: the vectorised sin/cos/tanh differ from the C library's in the
// last bits, so a step agrees with rk4_step to round-off (about 1e-15 relative, tested at 1e-12)
// and a closed-loop simulation drifts away from the scalar one at round-off level. The
// disturbance's sines of the common phase are the scalar ones (DisturbanceTrig), so only the
// heading's sin/cos and the Coulomb friction's tanh differ.
// Nothing here allocates or throws; preconditions are those of plant_derivative, per lane.
#include <array>
#include <span>
#include <string>
#include <vector>

#include "fleetform/common/types.hpp"
#include "fleetform/model/plant.hpp"
#include "fleetform/model/robot_params.hpp"

namespace fleetform::model {

inline constexpr int kPlantLanes = 8;

/// Up to kPlantLanes robots: state, held inputs and parameters, one array entry per lane. A lane
/// that is not set (or was cleared) holds a benign robot at rest and is stepped like the others.
struct alignas(64) PlantBatch {
  using Lanes = std::array<double, kPlantLanes>;
  // State (RobotState, per lane).
  alignas(64) Lanes x{}, y{}, theta{}, v{}, omega{};
  // Body force (N) and torque (N m) of the held wheel torques: (tau_R + tau_L)/r, R (tau_R -
  // tau_L)/r.
  alignas(64) Lanes force{}, torque{};
  // Parameters.
  alignas(64) Lanes mass{}, inertia{}, com_offset{};
  alignas(64) Lanes payload_time{}, payload_mass{}, payload_inertia{};
  alignas(64) Lanes viscous{}, coulomb{}, smoothing{};
  alignas(64) Lanes amplitude{}, cos_forward{}, sin_forward{}, cos_rotation{}, sin_rotation{};
  /// Per lane: the disturbance's sines of its frequency, one DisturbanceTrig per sub-step of
  /// rk4_substeps (entry s for the step from t_s + s dt_s); null when the amplitude is 0.
  std::array<const DisturbanceTrig*, kPlantLanes> trig{};
  // Outputs of rk4_substeps: sums of v and omega after every sub-step (odometry).
  alignas(64) Lanes v_sum{}, omega_sum{};

  PlantBatch() { clear(); }
  /// Every lane back to the benign robot at rest.
  void clear();
  /// Puts one robot into `lane` (0 <= lane < kPlantLanes). `trig` as the member of that name.
  void set_lane(int lane, const RobotParams& params, const DisturbancePhases& phases,
                const RobotState& state, const Vec2& wheel_torques, const DisturbanceTrig* trig);
  RobotState state(int lane) const;
};

/// `substeps` classical RK4 steps of every lane with the torques held: step s goes from
/// t_s + s dt_s to t_s + (s + 1) dt_s (times formed as the simulation forms them for rk4_step),
/// and v_sum / omega_sum receive the sums of v and omega after each step. `isa` (for tests):
/// null runs the kernel of the level in force (fleetform::simd_level(); SSE2 for `scalar`), else
/// the named one of plant_batch_isas().
/// @throws std::invalid_argument for an isa that is not in plant_batch_isas(), and when
/// FLEETFORM_SIMD is invalid (isa null).
void rk4_substeps(PlantBatch& batch, double t_s, double dt_s, int substeps,
                  const char* isa = nullptr);

/// The vectorised functions of the kernel, element by element (for tests): out[i] = f(x[i]).
/// @pre the spans have equal sizes.
void batch_sin_cos(std::span<const double> x, std::span<double> sin_out, std::span<double> cos_out);
void batch_tanh(std::span<const double> x, std::span<double> out);

/// Name of the instruction set the kernel runs with ("avx512f", "avx2" or "sse2"): the level in
/// force. @throws std::invalid_argument when FLEETFORM_SIMD is invalid.
const char* plant_batch_isa();
/// Every instruction set this CPU can run the kernel with, baseline first.
std::vector<std::string> plant_batch_isas();

}  // namespace fleetform::model
