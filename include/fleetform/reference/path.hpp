#pragma once
// Time-parametrised reference paths for a robot's control point P (the "reference" stage of
// docs/design.md §1.1): the leader's desired point p_d(t) and its first three time derivatives, all
// analytic so that no controller ever differences a reference.
//
// Path types (PathConfig::type):
//  - "hold":      p_d(t) = center for all t (a static leader; the caller sets `center` to the
//                 robot's start control point when the scenario gives none).
//  - "waypoints": constant speed `speed` along a polyline through `waypoints`. With
//                 corner_radius = 0 the corners are sharp: the position is continuous but the
//                 velocity jumps there (the acceleration is an impulse that sample() does not
//                 report: it returns zero acceleration on straight pieces). With corner_radius =
//                 rho > 0 every interior corner is replaced by a circular fillet of radius rho
//                 tangent to both segments, so the path is C^1 with |p''| = v^2/rho on the arcs
//                 (the acceleration still jumps between 0 and v^2/rho at the joins). Non-looping:
//                 the point starts at waypoints[0] and stops for good at the last waypoint (zero
//                 velocity afterwards). Looping: the polyline is closed (last -> first; a closing
//                 point equal to the first one is accepted and dropped) and repeated with period
//                 duration_s(); with fillets the corner at waypoints[0] is rounded too, so a lap
//                 starts where the first segment leaves that fillet.
//  - "circle":    p = center + radius (cos a, sin a), a = phase -/+ (speed/radius) tau,
//                 counter-clockwise unless `clockwise`. Constant speed.
//  - "figure8":   Lissajous 1:2 figure p = center + A (sin a, sin(2a)/2), A = radius (half-width),
//                 a = phase -/+ w tau. Its speed is not constant: |p'| = A w sqrt(cos^2 a + cos^2
//                 2a), between 0.66 and 1.41 times A w. w is chosen so that one lap (length_m())
//                 takes length_m()/speed, i.e. `speed` is the MEAN speed along the figure.
//                 `clockwise` reverses the direction of travel.
// tau = t - start_time. Before start_time every path holds its first point (start_point()) with
// zero derivatives; the velocity therefore jumps from 0 to the path speed at start_time.
#include <string>
#include <vector>

#include "fleetform/common/config_error.hpp"
#include "fleetform/common/named_enum.hpp"
#include "fleetform/common/types.hpp"
#include "fleetform/reference/reference.hpp"

namespace fleetform::reference {

/// The path shapes (scenario key `path.type`); see the list above.
enum class PathType { hold, waypoints, circle, figure8 };
}  // namespace fleetform::reference

template <>
struct fleetform::EnumNames<fleetform::reference::PathType> {
  static constexpr std::array values = {
      std::pair{reference::PathType::hold, std::string_view("hold")},
      std::pair{reference::PathType::waypoints, std::string_view("waypoints")},
      std::pair{reference::PathType::circle, std::string_view("circle")},
      std::pair{reference::PathType::figure8, std::string_view("figure8")}};
};

namespace fleetform::reference {

struct PathConfig {
  PathType type = PathType::hold;
  std::vector<Vec2> waypoints;  // waypoints: polyline through these points (m)
  double speed = 0.3;           // m/s along the path (waypoints, circle; mean speed for figure8)
  bool loop = false;            // waypoints: close the polyline and repeat
  double corner_radius = 0.0;   // m, waypoints: circular fillets at corners (0 = sharp corners)
  Vec2 center = Vec2::Zero();   // m, circle / figure8 centre, hold point
  double radius = 3.0;          // m, circle radius; figure8 half-width A
  double start_time = 0.0;      // s; before it, the path holds its first point
  double phase = 0.0;           // rad, circle / figure8 start angle a(start_time)
  bool clockwise = false;       // circle / figure8 direction of travel

  /// Appends one error per problem, keyed as in the scenario YAML ("speed", "waypoints", ...);
  /// never throws.
  void validate(ConfigErrors& errors) const;
};

class Path {
 public:
  /// Precomputes the pieces (segments and fillet arcs) and the figure-eight lap length.
  /// @throws std::invalid_argument "path.<key>: <message>" (the first problem) if `config` fails
  ///         validate().
  explicit Path(const PathConfig& config);

  /// p_d (m) and its first three time derivatives (m/s, m/s^2, m/s^3) at time t_s (s), for any
  /// finite t_s. No allocation; O(log pieces); never throws.
  Reference sample(double t_s) const;

  /// Length of one pass in m (one lap for looping waypoints, circle and figure8); 0 for hold.
  double length_m() const { return length_m_; }
  /// Time for one pass at `speed` in s; +inf for hold.
  double duration_s() const { return duration_s_; }
  /// The point held before start_time (m).
  Vec2 start_point() const { return start_point_; }
  const PathConfig& config() const { return config_; }

 private:
  enum class Kind { kHold, kWaypoints, kCircle, kFigure8 };
  // One piece of a waypoint path, parametrised by arc length u in [0, length] from s_start.
  struct Piece {
    double s_start = 0.0;  // arc length at the piece's start (m)
    double length = 0.0;   // m
    bool is_arc = false;
    Vec2 origin = Vec2::Zero();     // line: start point; arc: centre
    Vec2 direction = Vec2::Zero();  // line: unit direction
    double heading0 = 0.0;          // arc: heading of the tangent at u = 0 (rad)
    double turn_sign = 1.0;         // arc: +1 left (counter-clockwise), -1 right
    double arc_radius = 0.0;        // arc: m
  };

  Reference sample_waypoints(double tau_s) const;
  Reference sample_piece(const Piece& piece, double u_m) const;
  Reference sample_circle(double tau_s) const;
  Reference sample_figure8(double tau_s) const;

  PathConfig config_;
  Kind kind_ = Kind::kHold;
  std::vector<Piece> pieces_;
  Vec2 end_point_ = Vec2::Zero();
  Vec2 start_point_ = Vec2::Zero();
  double length_m_ = 0.0;
  double duration_s_ = 0.0;
  double angular_rate_ = 0.0;  // circle / figure8: signed da/dt (rad/s)
};

}  // namespace fleetform::reference
