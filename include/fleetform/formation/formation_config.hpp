#pragma once
// Configuration of the follower formation (docs/design.md §4, paper eqs. 13-25) and the
// geometric admissibility check of a spacing for robots with bodies.
#include <string_view>

#include "fleetform/common/config_error.hpp"
#include "fleetform/common/named_enum.hpp"

namespace fleetform::formation {

/// How a follower turns the field into its desired point (docs/design.md §4.4).
enum class ReferenceMode {
  direct,         // field evaluated at the robot's own control point: p_d = P, K_p = 0
  virtual_point,  // a holonomic point is integrated under the field and the robot tracks it
};

/// "direct" / "virtual_point"; returns false (and leaves `out` alone) for anything else.
bool parse_reference_mode(std::string_view text, ReferenceMode& out);
}  // namespace fleetform::formation

template <>
struct fleetform::EnumNames<fleetform::formation::ReferenceMode> {
  static constexpr std::array values = {
      std::pair{formation::ReferenceMode::direct, std::string_view("direct")},
      std::pair{formation::ReferenceMode::virtual_point, std::string_view("virtual_point")}};
};

namespace fleetform::formation {

/// How the polygon gets through a passage narrower than itself (docs/scenario.md "formation").
enum class AdaptMode {
  off,     // the polygon keeps its size; the obstacle field alone pushes the followers aside
  shrink,  // the radius (and the spacing with it) shrinks to the free width around the leader
  column,  // as shrink; where even min_radius does not fit, the followers fall in line behind
};

}  // namespace fleetform::formation

template <>
struct fleetform::EnumNames<fleetform::formation::AdaptMode> {
  static constexpr std::array values = {
      std::pair{formation::AdaptMode::off, std::string_view("off")},
      std::pair{formation::AdaptMode::shrink, std::string_view("shrink")},
      std::pair{formation::AdaptMode::column, std::string_view("column")}};
};

namespace fleetform::formation {

/// `formation.adapt`: the polygon in force follows the free width the leader's lidar measures
/// across its heading (nav::free_width, teammates masked): rho = clamp(min(left, right) -
/// r_follower - margin, min_radius, rho_nominal), the spacing scaled by the same factor (the
/// polygon keeps its shape). It shrinks at once and grows back at most at regrow_rate.
/// mode column: when even min_radius does not fit (room < min_radius), follower k (k = 1..n, in
/// the order of their positions along the leader's heading, the foremost first) tracks the point
/// of the leader's driven path k * column_spacing behind it; the polygon re-forms once the leader
/// has driven max(0, n * column_spacing - behind) + column_hold since the last scan that needed
/// the column (then the last follower has left the narrow part too).
struct AdaptConfig {
  AdaptMode mode = AdaptMode::off;
  double min_radius = 0.6;      // m, the smallest circumradius the polygon shrinks to
  double margin = 0.15;         // m, kept between a follower's body and the walls beside the leader
  double regrow_rate = 0.2;     // m/s, how fast the radius returns to its nominal value
  double ahead = 1.5;           // m, how far ahead of the leader the scan's points count
  double behind = 1.5;          // m, ... and behind it (the rear followers are still in the gap)
  double column_spacing = 1.0;  // m, arc length between consecutive robots of the column
  double column_hold = 0.5;     // m, the last follower's way beyond the narrow part, see above
  /// Appends one error per problem (key = YAML key under `adapt`), never throws.
  void validate(ConfigErrors& errors) const;
};

/// Field and formation parameters. Keys are the scenario YAML keys under `formation:`.
struct FormationConfig {
  double spacing = 2.0;                   // m, polygon side L (paper eq. 13), L <= sensing_range
  double sensing_range = 4.0;             // m, S_r: neighbours farther than this are not seen
  double attraction_gain = 4.0;           // 1/s, K_c (paper eq. 14)
  double repulsion_gain = 4.0;            // 1/s, K_a (paper eq. 21)
  double leader_safety_fraction = 0.5;    // leader repels followers inside this fraction of rho
  double leader_repulsion_gain = 4.0;     // 1/s
  double obstacle_safety_distance = 0.5;  // m beyond an obstacle's surface
  double obstacle_repulsion_gain = 4.0;   // 1/s
  double max_speed = 0.6;                 // m/s, saturation of the desired point velocity
  ReferenceMode reference_mode = ReferenceMode::direct;
  double sensing_noise = 0.0;        // m, std of each relative-position measurement
  double body_margin = 0.1;          // m, clearance kept between body discs (active protection)
  double body_repulsion_gain = 4.0;  // 1/s, gain of the body protection field
  bool fixed_orientation = false;    // slot-assignment mode: polygon orientation fixed
  double orientation = 0.0;          // rad, world angle of slot 0 when fixed_orientation
  AdaptConfig adapt;                 // through gaps narrower than the polygon

  /// Appends one error per problem (key = YAML key), never throws.
  void validate(ConfigErrors& errors) const;
};

/// Circumradius of the target polygon: rho = L / (2 sin(pi/n)) for n >= 2 (paper eq. 13).
/// For n = 1 there is no polygon; the single follower holds rho = L from the centre (a
/// convention of fleetform, so that it stays one spacing away from the leader). n < 1 -> 0.
/// spacing_m and the result in m; never throws.
double target_radius(double spacing_m, int followers);

/// Rejects formations whose robots cannot fit (key `spacing`, or `followers`). Rule (docs/design.md
/// §4.6): with a common heading -- the formation moving in one direction -- axle
/// centres are the control points translated by the same vector -d*heading, so the bodies are as
/// far apart as the control points. Hence the nominal polygon is body-collision-free iff
///   L   >= 2 r_f + body_margin          (two neighbouring followers, side L), and
///   rho >= r_f + r_l + body_margin      (each follower to the leader, whose control point is the
///                                        centre; skipped when the leader has no body, r_l = 0).
/// The margin is included so that the active body protection (fields.hpp) is idle at the nominal
/// polygon instead of fighting it. Headings that differ (e.g. neighbours facing away from each
/// other, whose axles are only L - 2d apart) are not excluded here; the body protection handles
/// them by pushing the control points (and with them the axles) apart. `lookahead_m` (d) is
/// checked for sanity (>= 0) and used in the message that explains this.
/// Also requires followers >= 1, body radii >= 0. Radii and lengths in m. Appends the problems to
/// `errors` (a bad `config` itself is left to FormationConfig::validate); never throws.
void validate_geometry(const FormationConfig& config, int followers, double body_radius_m,
                       double lookahead_m, ConfigErrors& errors);
/// Same with a leader body radius different from the followers' (0 = virtual leader, no body).
void validate_geometry(const FormationConfig& config, int followers, double body_radius_m,
                       double lookahead_m, double leader_body_radius_m, ConfigErrors& errors);

}  // namespace fleetform::formation
