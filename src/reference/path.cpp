#include "fleetform/reference/path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace fleetform::reference {
namespace {

// Relative tolerance for "the fillet fits": allows a fillet that uses exactly half a segment.
constexpr double kFitTolerance = 1e-9;

double cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

bool finite(const Vec2& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y());
}

// The vertices actually used: for a loop a closing point equal to the first one is dropped
// (users often write the closed polygon out in full).
std::vector<Vec2> effective_vertices(const PathConfig& c) {
  std::vector<Vec2> v = c.waypoints;
  if (c.loop && v.size() >= 3 && v.front() == v.back()) v.pop_back();
  return v;
}

// Signed turn angle at a corner from incoming direction a to outgoing direction b, in (-pi, pi].
double turn_angle(const Vec2& a, const Vec2& b) {
  return std::atan2(cross(a, b), a.dot(b));
}

std::string fmt_index(std::size_t i) {
  return std::to_string(i);
}

}  // namespace

void PathConfig::validate(ConfigErrors& errors) const {
  const bool is_waypoints = type == PathType::waypoints;
  if (to_string(type).empty()) {
    errors.push_back({"type", "unknown path type (expected " + enum_choices<PathType>() + ")"});
  }
  if (!(std::isfinite(speed) && speed > 0.0)) errors.push_back({"speed", "must be > 0 m/s"});
  if (!(std::isfinite(radius) && radius > 0.0)) errors.push_back({"radius", "must be > 0 m"});
  if (!std::isfinite(start_time)) errors.push_back({"start_time", "must be finite"});
  if (!std::isfinite(phase)) errors.push_back({"phase", "must be finite"});
  if (!finite(center)) errors.push_back({"center", "must be finite"});
  if (!(std::isfinite(corner_radius) && corner_radius >= 0.0)) {
    errors.push_back({"corner_radius", "must be >= 0 m"});
  }
  if (!is_waypoints) {
    if (!waypoints.empty()) {
      errors.push_back({"waypoints", "only used by type 'waypoints' (type is '" +
                                         std::string(to_string(type)) + "')"});
    }
    return;
  }

  // Waypoint geometry.
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    if (!finite(waypoints[i])) {
      errors.push_back({"waypoints", "waypoint " + fmt_index(i) + " is not finite"});
      return;
    }
  }
  const std::vector<Vec2> v = effective_vertices(*this);
  if (v.size() < 2) {
    errors.push_back({"waypoints", "needs at least 2 points"});
    return;
  }
  const std::size_t n = v.size();
  const std::size_t segments = loop ? n : n - 1;
  for (std::size_t i = 0; i < segments; ++i) {
    if (v[i] == v[(i + 1) % n]) {
      errors.push_back({"waypoints", "waypoints " + fmt_index(i) + " and " +
                                         fmt_index((i + 1) % n) +
                                         " coincide (duplicate consecutive points)"});
      return;
    }
  }
  if (!(std::isfinite(corner_radius) && corner_radius > 0.0)) return;
  // A fillet of radius rho at a corner turning by phi trims rho tan(|phi|/2) off both adjacent
  // segments; it must use at most half of each so that neighbouring fillets cannot overlap.
  for (std::size_t k = loop ? 0 : 1; k < (loop ? n : n - 1); ++k) {
    const Vec2& prev = v[(k + n - 1) % n];
    const Vec2& next = v[(k + 1) % n];
    const Vec2 in = v[k] - prev, out = next - v[k];
    const double phi = std::abs(turn_angle(in, out));
    if (phi > kPi - 1e-6) {
      errors.push_back({"corner_radius", "cannot round the reversal at waypoint " + fmt_index(k) +
                                             " (the path turns back by 180 degrees)"});
      continue;
    }
    const double trim = corner_radius * std::tan(0.5 * phi);
    const double half_shortest = 0.5 * std::min(in.norm(), out.norm());
    if (trim > half_shortest * (1.0 + kFitTolerance)) {
      errors.push_back({"corner_radius", "too large at waypoint " + fmt_index(k) +
                                             ": the fillet needs " + std::to_string(trim) +
                                             " m of each adjacent segment, at most " +
                                             std::to_string(half_shortest) +
                                             " m (half the shorter segment) is available"});
    }
  }
}

Path::Path(const PathConfig& config) : config_(config) {
  ConfigErrors errors;
  config.validate(errors);
  if (!errors.empty()) {
    throw std::invalid_argument("path." + errors.front().key + ": " + errors.front().message);
  }
  const double sign = config.clockwise ? -1.0 : 1.0;
  if (config.type == PathType::hold) {
    kind_ = Kind::kHold;
    start_point_ = end_point_ = config.center;
    length_m_ = 0.0;
    duration_s_ = std::numeric_limits<double>::infinity();
    return;
  }
  if (config.type == PathType::circle) {
    kind_ = Kind::kCircle;
    length_m_ = 2.0 * kPi * config.radius;
    duration_s_ = length_m_ / config.speed;
    angular_rate_ = sign * config.speed / config.radius;
    start_point_ = sample_circle(0.0).point;
    return;
  }
  if (config.type == PathType::figure8) {
    kind_ = Kind::kFigure8;
    // Lap length A * integral_0^2pi sqrt(cos^2 a + cos^2 2a) da. The integrand is smooth and
    // periodic, so the trapezoidal rule converges exponentially fast.
    constexpr int kSamples = 4096;
    double sum = 0.0;
    for (int i = 0; i < kSamples; ++i) {
      const double a = 2.0 * kPi * i / kSamples;
      sum += std::hypot(std::cos(a), std::cos(2.0 * a));
    }
    length_m_ = config.radius * sum * (2.0 * kPi / kSamples);
    duration_s_ = length_m_ / config.speed;
    angular_rate_ = sign * 2.0 * kPi / duration_s_;  // one lap (a += 2 pi) per duration_s_
    start_point_ = sample_figure8(0.0).point;
    return;
  }

  // Waypoints: build lines and fillet arcs.
  kind_ = Kind::kWaypoints;
  const std::vector<Vec2> v = effective_vertices(config);
  const std::size_t n = v.size();
  const std::size_t segments = config.loop ? n : n - 1;
  const double rho = config.corner_radius;
  // trim[k]: length cut from both segments adjacent to vertex k by its fillet.
  std::vector<double> trim(n, 0.0), phi(n, 0.0);
  if (rho > 0.0) {
    for (std::size_t k = config.loop ? 0 : 1; k < (config.loop ? n : n - 1); ++k) {
      phi[k] = turn_angle(v[k] - v[(k + n - 1) % n], v[(k + 1) % n] - v[k]);
      trim[k] = rho * std::tan(0.5 * std::abs(phi[k]));
    }
  }
  pieces_.reserve(2 * segments);
  double s = 0.0;
  for (std::size_t i = 0; i < segments; ++i) {
    const std::size_t j = (i + 1) % n;
    const Vec2 d = (v[j] - v[i]).normalized();
    // Segment i runs from vertex i to vertex j, shortened by both fillets.
    Piece line;
    line.s_start = s;
    line.origin = v[i] + d * trim[i];
    line.direction = d;
    line.length = (v[j] - v[i]).norm() - trim[i] - trim[j];
    pieces_.push_back(line);
    s += line.length;
    // Then the fillet at vertex j, if that corner is rounded (C^1 path, |p''| = v^2/rho on it).
    if (trim[j] > 0.0) {
      Piece arc;
      arc.is_arc = true;
      arc.s_start = s;
      arc.turn_sign = phi[j] > 0.0 ? 1.0 : -1.0;
      arc.arc_radius = rho;
      arc.heading0 = std::atan2(d.y(), d.x());
      const Vec2 tangent_point = v[j] - d * trim[j];
      const Vec2 left_normal(-d.y(), d.x());
      arc.origin = tangent_point + arc.turn_sign * rho * left_normal;
      arc.length = rho * std::abs(phi[j]);
      pieces_.push_back(arc);
      s += arc.length;
    }
  }
  length_m_ = s;
  duration_s_ = length_m_ / config.speed;
  start_point_ = pieces_.front().origin;
  end_point_ = v.back();
}

Reference Path::sample(double t_s) const {
  const double tau = t_s - config_.start_time;
  if (kind_ == Kind::kHold || !(tau > 0.0)) {
    Reference r;
    r.point = start_point_;
    return r;
  }
  switch (kind_) {
    case Kind::kWaypoints:
      return sample_waypoints(tau);
    case Kind::kCircle:
      return sample_circle(tau);
    case Kind::kFigure8:
      return sample_figure8(tau);
    case Kind::kHold:
      break;
  }
  return Reference{};
}

Reference Path::sample_waypoints(double tau_s) const {
  double s = config_.speed * tau_s;
  if (!config_.loop && s >= length_m_) {
    Reference r;  // stopped at the last waypoint for good
    r.point = end_point_;
    return r;
  }
  if (config_.loop) s = std::fmod(s, length_m_);
  // Last piece whose start is <= s.
  auto it = std::upper_bound(pieces_.begin(), pieces_.end(), s,
                             [](double value, const Piece& p) { return value < p.s_start; });
  const Piece& piece = (it == pieces_.begin()) ? pieces_.front() : *(it - 1);
  return sample_piece(piece, std::min(s - piece.s_start, piece.length));
}

Reference Path::sample_piece(const Piece& piece, double u_m) const {
  const double v = config_.speed;
  Reference r;
  if (!piece.is_arc) {
    r.point = piece.origin + piece.direction * u_m;
    r.point_velocity = v * piece.direction;
    return r;
  }
  // Arc of radius rho turning with sign s: tangent heading psi(u) = psi0 + s u / rho, position
  // p = c + s rho (sin psi, -cos psi), so dp/du = (cos psi, sin psi). With u = v t:
  // p' = v T, p'' = s v^2/rho N, p''' = -v^3/rho^2 T, T = (cos psi, sin psi), N = (-sin psi, cos
  // psi).
  const double rho = piece.arc_radius, sgn = piece.turn_sign;
  const double psi = piece.heading0 + sgn * u_m / rho;
  const Vec2 tangent(std::cos(psi), std::sin(psi));
  const Vec2 normal(-tangent.y(), tangent.x());
  r.point = piece.origin - sgn * rho * normal;
  r.point_velocity = v * tangent;
  r.point_acceleration = sgn * v * v / rho * normal;
  r.point_jerk = -v * v * v / (rho * rho) * tangent;
  return r;
}

Reference Path::sample_circle(double tau_s) const {
  // Reduce time modulo one lap first so the angle stays small over long runs.
  const double w = angular_rate_, rad = config_.radius;
  const double a = config_.phase + w * std::fmod(tau_s, duration_s_);
  const Vec2 e(std::cos(a), std::sin(a));
  const Vec2 e_perp(-e.y(), e.x());
  Reference r;
  r.point = config_.center + rad * e;
  r.point_velocity = rad * w * e_perp;
  r.point_acceleration = -rad * w * w * e;
  r.point_jerk = -rad * w * w * w * e_perp;
  return r;
}

Reference Path::sample_figure8(double tau_s) const {
  // Lissajous 1:2: x = A sin a, y = (A/2) sin 2a, a = phase + w tau.
  const double w = angular_rate_, amp = config_.radius;
  const double a = config_.phase + w * std::fmod(tau_s, duration_s_);
  const double s1 = std::sin(a), c1 = std::cos(a), s2 = std::sin(2.0 * a), c2 = std::cos(2.0 * a);
  Reference r;
  r.point = config_.center + amp * Vec2(s1, 0.5 * s2);
  r.point_velocity = amp * w * Vec2(c1, c2);
  r.point_acceleration = -amp * w * w * Vec2(s1, 2.0 * s2);
  r.point_jerk = -amp * w * w * w * Vec2(c1, 4.0 * c2);
  return r;
}

}  // namespace fleetform::reference
