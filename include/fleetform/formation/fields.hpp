#pragma once
// Potential fields of the followers (docs/design.md §4, paper eqs. 14-25 with corrected
// gradients), evaluated on control points in (x, y) only. Every field u is minus the gradient of
// the potential V given next to it, so tests can check u = -grad V by finite differences.
//
//   attraction  V = 1/2 K_c (R_ci - rho)^2              u = -K_c (R_ci - rho) (p_i - p_c)/R_ci
//   pair        V = 1/2 K_a (L - R_ij)^2, R_ij <= L     u =  K_a (L - R_ij) (p_i - p_j)/R_ij
//   leader      V = 1/2 K_l (f rho - R_ci)^2, R_ci < f rho
//   obstacle    V = 1/2 K_o (r_o + delta - R)^2 inside the safety shell of a circle; for the
//               other geometry of the world (polygons, walls, bounds, map) the same law on the
//               signed distance s to the nearest surface point: V = 1/2 K_o (delta - s)^2, s <
//               delta
//   body        V = 1/2 K_b (D_ij - A_ij)^2, A_ij < D_ij = r_i + r_j + body_margin, on AXLE
//               centres a_i (not control points); its velocity is applied to the control point.
//               Why this is sound: under the look-ahead law the axle moves along its heading h with
//               speed h.u, so a push u = k (a_i - a_j) changes |a_i - a_j| at the rate
//               k (h.e)^2 |a_i - a_j| >= 0 -- the body distance never decreases because of it.
//
// Coincident points (R < kCoincident_m) have no gradient direction; a deterministic tie-break
// direction derived from the robots' ids is used instead (opposite for the two robots of a pair),
// so robots started at one point separate with finite, non-zero, non-NaN velocities.
//
// Units: positions and radii in m, gains k in 1/s, so every field u is a velocity in m/s and every
// potential V is in m^2/s. Only the functions that say so throw; their checks are one pointer or
// size comparison, so they stay on in Release.
#include <array>
#include <cstdint>
#include <span>

#include "fleetform/common/rng.hpp"
#include "fleetform/common/types.hpp"
#include "fleetform/formation/formation_config.hpp"
#include "fleetform/formation/neighbor_grid.hpp"
#include "fleetform/world/world.hpp"

namespace fleetform::formation {

inline constexpr double kCoincident_m = 1e-9;

using fleetform::CircleObstacle;

// ---- Elementary kernels (one term each) --------------------------------------------------------

/// Ring spring V = 1/2 k (|p - c| - rho)^2 and u = -grad_p V. @pre `tie` is a unit vector; it gives
/// the direction when |p - c| < kCoincident_m.
double ring_potential(const Vec2& p, const Vec2& c, double rho, double k);
Vec2 ring_field(const Vec2& p, const Vec2& c, double rho, double k, const Vec2& tie);

/// Shell repulsion V = 1/2 k (r0 - |p - c|)^2 for |p - c| < r0, else 0; u = -grad_p V points away
/// from c. Pair repulsion (r0 = L), leader (r0 = f rho), obstacles (r0 = radius + delta) and body
/// protection (r0 = D_ij) are all this kernel. @pre `tie` is a unit vector (used when p ~ c).
double shell_potential(const Vec2& p, const Vec2& c, double r0, double k);
Vec2 shell_field(const Vec2& p, const Vec2& c, double r0, double k, const Vec2& tie);

/// Slot spring V = 1/2 k |p - s|^2, u = -k (p - s) (slot-assignment mode).
double slot_potential(const Vec2& p, const Vec2& s, double k);
Vec2 slot_field(const Vec2& p, const Vec2& s, double k);

/// Deterministic unit tie-break directions: for robot `id` alone (centre, obstacle `salt`), and
/// for the pair (i, j): pair_tie(i, j) == -pair_tie(j, i).
Vec2 self_tie(int id, std::uint64_t salt);
Vec2 pair_tie(int i, int j);

/// v scaled down to norm max_speed if longer (the "sat" of docs/design.md §4.3), direction kept.
/// @pre max_speed >= 0.
Vec2 saturate(const Vec2& v, double max_speed);

/// Slot k of n at p_c + rho (cos(phi + 2 pi k/n), sin(phi + 2 pi k/n)); n < 1 counts as 1.
Vec2 slot_position(const Vec2& centre, double rho, double orientation_rad, int n, int k);

// ---- The follower field ------------------------------------------------------------------------

/// Everything the field of a follower needs besides the follower itself. All robots of the world
/// share one id space (indices into control_points / axles); the grid must have been built on
/// `control_points`. All spans are caller-owned and only read.
struct FieldContext {
  const FormationConfig* config = nullptr;
  double target_radius_m = 0.0;  // rho = target_radius(config->spacing, group_size)
  /// Pair-repulsion distance L in force (m): config->spacing, unless `formation.adapt` has
  /// scaled the polygon down with rho; 0 means config->spacing.
  double spacing_m = 0.0;
  int group_size = 0;                    // n, used for slot positions
  Vec2 centre = Vec2::Zero();            // p_c, the formation centre (leader's control point)
  Vec2 centre_velocity = Vec2::Zero();   // dp_c/dt, feed-forward
  std::span<const Vec2> control_points;  // all robots, by id (what `grid` was built on)
  std::span<const Vec2> axles;           // axle centres, by id
  /// Body radius by id; 0 = no body (a virtual leader). Empty: every robot has body_radius_m.
  std::span<const double> body_radii_m;
  double body_radius_m = 0.55;
  /// 1 if the robot takes part in pair repulsion (followers of any group), 0 if not (leaders:
  /// the centre has its own leader term). Empty: every robot takes part.
  std::span<const std::uint8_t> pair_repulsive;
  const NeighborGrid* grid = nullptr;
  /// Column mode of `formation.adapt`: by id, the point on the leader's driven path a follower
  /// falls in line at; when non-empty it replaces the ring (or slot) attraction by the slot
  /// spring V = 1/2 K_c |p - s_i|^2 towards path_points[id]. Empty: the polygon.
  std::span<const Vec2> path_points;
  std::span<const CircleObstacle> obstacles;
  /// Robots stopped by a fault (docs/scenario.md "Faults"): discs repelled like `obstacles`, and
  /// in addition walked around -- inside their safety shell the part of the field that points
  /// into the disc is re-issued along its tangent, on the side of the field's own tangential part
  /// (see desired_point_velocity). Empty unless a robot has stopped, so fault-free runs are
  /// unchanged.
  std::span<const CircleObstacle> halted_bodies;
  /// The world's geometry besides the circles of `obstacles` (polygons, walls, bounds, map), or
  /// null: repelled by the same shell law on the distance to its nearest surface point
  /// (World::nearest), the control point kept delta off it and the body disc body_margin off it.
  const world::World* geometry = nullptr;
  /// Largest look-ahead d of any robot: bodies closer than D_ij are found by querying control
  /// points within |q - a_self| + d_max + D_max of the evaluation point q, whatever S_r is
  /// (contact is always sensed; S_r limits only the formation's pair repulsion).
  double max_lookahead_m = 0.8;
};

/// L of the pair repulsion: ctx.spacing_m when set (> 0), else ctx.config->spacing.
/// @pre ctx.config is not null.
inline double spacing_in_force(const FieldContext& ctx) {
  return ctx.spacing_m > 0.0 ? ctx.spacing_m : ctx.config->spacing;
}

inline constexpr int kMaxBodyContacts = 8;

/// The field terms of one follower, each in m/s.
struct FieldTerms {
  Vec2 attraction = Vec2::Zero();
  Vec2 repulsion = Vec2::Zero();
  Vec2 leader = Vec2::Zero();
  Vec2 obstacle = Vec2::Zero();
  Vec2 body = Vec2::Zero();
  /// Unit normals (pointing away from the other body/obstacle) of the body contacts inside the
  /// protection distance, for the safety filter of desired_point_velocity (first
  /// kMaxBodyContacts found; more cannot be stored without allocation).
  std::array<Vec2, kMaxBodyContacts> contact_normals;
  int contacts = 0;
  Vec2 sum() const { return attraction + repulsion + leader + obstacle + body; }
};

/// Field of follower `self_id` evaluated at the point q (its control point in `direct` mode, its
/// virtual point in `virtual_point` mode), with its axle centre `axle` for the body term.
/// Neighbours: robots j != self_id whose true control point is within S_r of q (pair repulsion,
/// only those with R_ij <= L contribute) and any robot whose body is within protection distance.
/// slot < 0: ring attraction (paper eq. 19); slot >= 0: attraction to that slot (fixed
/// orientation mode). With config->sensing_noise > 0 and noise != nullptr, every relative
/// position measurement (neighbours, centre) gets independent N(0, sigma^2 I) noise.
/// @pre control_points and axles (and body_radii_m, pair_repulsive unless empty) hold every id the
///      grid reports, self_id included; the grid was built on control_points. No allocation.
/// @throws std::invalid_argument if ctx.config or ctx.grid is null.
FieldTerms follower_field(const FieldContext& ctx, int self_id, const Vec2& q, const Vec2& axle,
                          int slot = -1, Rng* noise = nullptr);

/// Desired point velocity dp_d = sat(f(u + circulation) + body, max_speed), u = dp_c + attraction
/// + repulsion + leader + obstacle, where f is a body safety filter: the linear body spring alone
/// can be overpowered by a far-away attraction (observed: holonomic points squeezed to 1.099 m
/// with 1.1 m bodies). For each contact normal e inside the protection distance:
///  - circulation (docs/design.md §4.3): the speed c = -e.u > 0 with which u pushes into
///    the contact is re-issued along the contact tangent t (e rotated by +-90 degrees: sliding
///    around the other body), on the side of u's tangential part if |t.u| > c, else
///    counter-clockwise around the other body. Without it a radial attraction straight into a
///    contact is a local minimum (clustered starts stuck). Zero when nothing pushes into a contact.
///  - f first projects onto the cone {v : e.v >= 0 for all contacts} (exact Euclidean projection),
///    then, for a robot with look-ahead (axle a_dot = h h^T v, h = heading from control point
///    minus axle), removes the along-heading part (h.v) h if e.(h h^T v) < 0 for any contact (the
///    robot only turns). For a holonomic point (control point == axle) only the cone projection.
/// The body term is then added (it never approaches: see the header comment) and the sum
/// saturated (scaling keeps signs). @pre as follower_field. No allocation.
/// @throws std::invalid_argument if ctx.config or ctx.grid is null.
Vec2 desired_point_velocity(const FieldContext& ctx, int self_id, const Vec2& q, const Vec2& axle,
                            int slot = -1, Rng* noise = nullptr);

/// The same for a whole group: out[k] is the desired velocity of follower follower_ids[k],
/// evaluated at eval_points[k] (empty span: at its own control point = `direct` mode) with slot
/// slots[k] (empty span: ring attraction). `out` must have follower_ids.size() elements.
/// No allocation. @pre as follower_field, for every id in follower_ids.
/// @throws std::invalid_argument if out.size() != follower_ids.size(), if eval_points or slots is
///         neither empty nor of that size, or if ctx.config or ctx.grid is null.
void desired_point_velocities(const FieldContext& ctx, std::span<const int> follower_ids,
                              std::span<const Vec2> eval_points, std::span<const int> slots,
                              std::span<Vec2> out, Rng* noise = nullptr);

/// Potential whose negative gradient w.r.t. q is attraction + repulsion + leader + obstacle of
/// follower_field (noise-free), in m^2/s. Used by the finite-difference tests.
/// @throws std::invalid_argument if ctx.config or ctx.grid is null.
double follower_potential(const FieldContext& ctx, int self_id, const Vec2& q, int slot = -1);
/// Body-protection potential as a function of the follower's axle centre: -grad_axle of it is
/// the `body` term (when q = the follower's control point, or its neighbour set covers the bodies).
/// @throws std::invalid_argument if ctx.config or ctx.grid is null.
double body_potential(const FieldContext& ctx, int self_id, const Vec2& q, const Vec2& axle);

// ---- Slot assignment (fixed_orientation mode) --------------------------------------------------

/// Assigns slots 0..n-1 (n = points.size()) to points: both are ordered by angle around the
/// centre and the cyclic shift with the least sum of squared distances is chosen, so the
/// assignment keeps the robots' angular order (no crossing paths). O(n^2) -- call once at start.
/// out[k] = slot of points[k]. Allocates (two vectors of n).
/// @throws std::invalid_argument if out.size() != points.size().
void assign_slots(std::span<const Vec2> points, const Vec2& centre, double rho,
                  double orientation_rad, std::span<int> out);

}  // namespace fleetform::formation
