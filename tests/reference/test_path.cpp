#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "fleetform/reference/path.hpp"

namespace fr = fleetform::reference;
using fleetform::ConfigErrors;
using fleetform::kPi;
using fleetform::Vec2;
using fleetform::reference::PathType;

namespace {

fr::PathConfig waypoint_config(std::vector<Vec2> points, bool loop, double corner_radius) {
  fr::PathConfig c;
  c.type = PathType::waypoints;
  c.waypoints = std::move(points);
  c.loop = loop;
  c.corner_radius = corner_radius;
  c.speed = 0.5;
  return c;
}

// An L-shaped route with a left and a right turn of different angles.
std::vector<Vec2> zigzag() {
  return {{0, 0}, {4, 0}, {6, 3}, {10, 2}};
}
std::vector<Vec2> square() {
  return {{0, 0}, {5, 0}, {5, 5}, {0, 5}};
}

bool has_key(const ConfigErrors& errors, const std::string& key) {
  return std::any_of(errors.begin(), errors.end(),
                     [&](const fleetform::ConfigError& e) { return e.key == key; });
}

// Times where a finite-difference stencil of half-width `h` does not straddle a breakpoint: the
// joins between pieces (waypoints), start_time and the end of a non-looping path.
std::vector<double> times_off_breakpoints(const fr::Path& path, double t0, double t1, int count,
                                          double h) {
  std::vector<double> breaks = {path.config().start_time};
  if (path.config().type == PathType::waypoints) {
    // The joins are where the velocity (sharp corners, the stop) or the acceleration (line/arc)
    // jumps: find them with a fine scan and keep the stencils away from them.
    const double dt = 1e-3;
    fr::Reference prev = path.sample(t0 - 10 * h);
    for (double t = t0 - 10 * h + dt; t <= t1 + 10 * h; t += dt) {
      const fr::Reference cur = path.sample(t);
      if ((cur.point_velocity - prev.point_velocity).norm() > 1e-2 ||
          (cur.point_acceleration - prev.point_acceleration).norm() > 1e-2) {
        breaks.push_back(t - 0.5 * dt);
      }
      prev = cur;
    }
  }
  std::vector<double> times;
  for (int i = 0; i < count; ++i) {
    const double t = t0 + (t1 - t0) * (i + 0.5) / count;
    bool ok = true;
    for (double b : breaks) ok = ok && std::abs(t - b) > 3 * h + 1e-3;
    if (ok) times.push_back(t);
  }
  return times;
}

// Checks p', p'' and p''' of `sample` against central differences of the next-lower derivative.
void expect_derivatives_match(const fr::Path& path, double t0, double t1) {
  const double h = 1e-4;
  const auto times = times_off_breakpoints(path, t0, t1, 400, h);
  ASSERT_GT(times.size(), 200u);
  for (double t : times) {
    const fr::Reference m = path.sample(t - h), c = path.sample(t), p = path.sample(t + h);
    const Vec2 fd_v = (p.point - m.point) / (2 * h);
    const Vec2 fd_a = (p.point_velocity - m.point_velocity) / (2 * h);
    const Vec2 fd_j = (p.point_acceleration - m.point_acceleration) / (2 * h);
    // Central differences have O(h^2) error: scale-aware tolerances.
    EXPECT_LT((fd_v - c.point_velocity).norm(), 1e-6) << "velocity at t=" << t;
    EXPECT_LT((fd_a - c.point_acceleration).norm(), 1e-6) << "acceleration at t=" << t;
    EXPECT_LT((fd_j - c.point_jerk).norm(), 1e-6) << "jerk at t=" << t;
  }
}

}  // namespace

TEST(PathValidation, DefaultsAreValid) {
  ConfigErrors errors;
  fr::PathConfig{}.validate(errors);
  EXPECT_TRUE(errors.empty());
}

TEST(PathValidation, ReportsEachBadKey) {
  fr::PathConfig c;
  c.type = static_cast<PathType>(9);  // not a listed value
  c.speed = 0.0;
  c.radius = -1.0;
  c.start_time = std::numeric_limits<double>::quiet_NaN();
  c.phase = std::numeric_limits<double>::infinity();
  c.corner_radius = -0.1;
  c.center = Vec2(std::numeric_limits<double>::quiet_NaN(), 0.0);
  ConfigErrors errors;
  c.validate(errors);
  for (const char* key :
       {"type", "speed", "radius", "start_time", "phase", "corner_radius", "center"}) {
    EXPECT_TRUE(has_key(errors, key)) << key;
  }
  EXPECT_EQ(errors.size(), 7u);
}

TEST(PathValidation, WaypointProblems) {
  {
    ConfigErrors errors;
    waypoint_config({{1, 1}}, false, 0.0).validate(errors);
    ASSERT_EQ(errors.size(), 1u);
    EXPECT_EQ(errors[0].key, "waypoints");
  }
  {
    ConfigErrors errors;
    waypoint_config({{0, 0}, {1, 0}, {1, 0}, {2, 2}}, false, 0.0).validate(errors);
    ASSERT_EQ(errors.size(), 1u);
    EXPECT_EQ(errors[0].key, "waypoints");
  }
  {
    // A loop whose closing point repeats the first is accepted (the duplicate is dropped).
    ConfigErrors errors;
    waypoint_config({{0, 0}, {5, 0}, {5, 5}, {0, 0}}, true, 0.0).validate(errors);
    EXPECT_TRUE(errors.empty());
  }
  {
    ConfigErrors errors;
    fr::PathConfig c;
    c.type = PathType::circle;
    c.waypoints = {{0, 0}, {1, 0}};  // would be silently ignored
    c.validate(errors);
    ASSERT_EQ(errors.size(), 1u);
    EXPECT_EQ(errors[0].key, "waypoints");
  }
}

TEST(PathValidation, CornerRadiusMustFitHalfOfEachAdjacentSegment) {
  // Right-angle corners on a 5 m square: the fillet trims rho tan(45 deg) = rho from each side,
  // so rho <= 2.5 m fits and rho = 2.6 m does not.
  ConfigErrors ok, bad;
  waypoint_config(square(), true, 2.5).validate(ok);
  EXPECT_TRUE(ok.empty());
  waypoint_config(square(), true, 2.6).validate(bad);
  ASSERT_FALSE(bad.empty());
  EXPECT_TRUE(has_key(bad, "corner_radius"));
  // The same radius fits the open route (its first/last vertices are not rounded) only if the
  // interior corners fit: here they do.
  ConfigErrors open;
  waypoint_config({{0, 0}, {5, 0}, {5, 5}}, false, 2.5).validate(open);
  EXPECT_TRUE(open.empty());
  // A 180-degree reversal cannot be rounded.
  ConfigErrors reversal;
  waypoint_config({{0, 0}, {5, 0}, {1, 0}}, false, 0.1).validate(reversal);
  EXPECT_TRUE(has_key(reversal, "corner_radius"));
  // ... but is fine with sharp corners.
  ConfigErrors sharp;
  waypoint_config({{0, 0}, {5, 0}, {1, 0}}, false, 0.0).validate(sharp);
  EXPECT_TRUE(sharp.empty());
}

TEST(PathValidation, ConstructorRejectsInvalidConfig) {
  fr::PathConfig c;
  c.type = PathType::waypoints;
  EXPECT_THROW(fr::Path{c}, std::invalid_argument);
}

TEST(Path, HoldIsConstant) {
  fr::PathConfig c;
  c.center = Vec2(1.6, 1.7);
  const fr::Path path(c);
  EXPECT_EQ(path.length_m(), 0.0);
  EXPECT_TRUE(std::isinf(path.duration_s()));
  for (double t : {-5.0, 0.0, 0.3, 10.0, 1e6}) {
    const fr::Reference r = path.sample(t);
    EXPECT_EQ(r.point, Vec2(1.6, 1.7));
    EXPECT_EQ(r.point_velocity, Vec2::Zero());
    EXPECT_EQ(r.point_acceleration, Vec2::Zero());
    EXPECT_EQ(r.point_jerk, Vec2::Zero());
  }
}

TEST(Path, SharpPolylineHasExactLengthSpeedAndStops) {
  const fr::Path path(waypoint_config(zigzag(), false, 0.0));
  const double expected = 4.0 + std::hypot(2.0, 3.0) + std::hypot(4.0, 1.0);
  EXPECT_NEAR(path.length_m(), expected, 1e-12);
  EXPECT_NEAR(path.duration_s(), expected / 0.5, 1e-12);
  EXPECT_EQ(path.start_point(), Vec2(0, 0));
  // Halfway along the first segment.
  EXPECT_NEAR((path.sample(4.0).point - Vec2(2, 0)).norm(), 0.0, 1e-12);
  // At every waypoint at the right time.
  double s = 0.0;
  const auto v = zigzag();
  for (std::size_t i = 1; i < v.size(); ++i) {
    s += (v[i] - v[i - 1]).norm();
    EXPECT_NEAR((path.sample(s / 0.5).point - v[i]).norm(), 0.0, 1e-9) << i;
  }
  // Speed on every segment, then stopped at the last point.
  for (double t = 0.01; t < path.duration_s(); t += 0.37) {
    EXPECT_NEAR(path.sample(t).point_velocity.norm(), 0.5, 1e-12);
  }
  for (double t : {path.duration_s(), path.duration_s() + 0.1, 1e5}) {
    const fr::Reference r = path.sample(t);
    EXPECT_EQ(r.point, v.back());
    EXPECT_EQ(r.point_velocity, Vec2::Zero());
    EXPECT_EQ(r.point_acceleration, Vec2::Zero());
  }
}

TEST(Path, SharpCornerVelocityJumps) {
  // Documented behaviour: at a sharp corner the velocity direction switches instantly.
  const fr::Path path(waypoint_config({{0, 0}, {4, 0}, {4, 4}}, false, 0.0));
  const double t_corner = 4.0 / 0.5;
  EXPECT_NEAR((path.sample(t_corner - 1e-6).point_velocity - Vec2(0.5, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((path.sample(t_corner + 1e-6).point_velocity - Vec2(0, 0.5)).norm(), 0.0, 1e-12);
}

TEST(Path, FilletedPolylineGeometry) {
  const double rho = 1.0;
  const fr::Path path(waypoint_config(zigzag(), false, rho));
  // Length = polyline length - sum over corners of (2 rho tan(phi/2) - rho phi).
  const auto v = zigzag();
  double expected = 0.0;
  for (std::size_t i = 1; i < v.size(); ++i) expected += (v[i] - v[i - 1]).norm();
  for (std::size_t k = 1; k + 1 < v.size(); ++k) {
    const Vec2 a = v[k] - v[k - 1], b = v[k + 1] - v[k];
    const double phi = std::acos(a.normalized().dot(b.normalized()));
    expected -= 2 * rho * std::tan(phi / 2) - rho * phi;
  }
  EXPECT_NEAR(path.length_m(), expected, 1e-12);

  // Constant speed everywhere; on arcs |p''| = v^2/rho, perpendicular to the velocity; on lines 0.
  int arc_samples = 0, line_samples = 0;
  for (double t = 0.005; t < path.duration_s(); t += 0.01) {
    const fr::Reference r = path.sample(t);
    EXPECT_NEAR(r.point_velocity.norm(), 0.5, 1e-12);
    const double acc = r.point_acceleration.norm();
    if (acc > 0.0) {
      ++arc_samples;
      EXPECT_NEAR(acc, 0.25 / rho, 1e-12);
      EXPECT_NEAR(r.point_acceleration.dot(r.point_velocity), 0.0, 1e-12);
      EXPECT_NEAR(r.point_jerk.norm(), 0.125 / (rho * rho), 1e-12);
    } else {
      ++line_samples;
    }
  }
  EXPECT_GT(arc_samples, 100);
  EXPECT_GT(line_samples, 100);

  // C^1: position and velocity continuous everywhere (in particular at the line/arc joins),
  // checked on a fine grid: a jump would show as a step far above v dt.
  const double dt = 1e-4;
  fr::Reference prev = path.sample(dt);
  for (double t = 2 * dt; t < path.duration_s(); t += dt) {
    const fr::Reference cur = path.sample(t);
    ASSERT_LT((cur.point - prev.point).norm(), 0.5 * dt * 1.0001) << t;
    ASSERT_LT((cur.point_velocity - prev.point_velocity).norm(), 0.25 / rho * dt * 1.0001) << t;
    prev = cur;
  }
  // The path passes the end waypoint exactly and stops there.
  EXPECT_NEAR((path.sample(path.duration_s() - 1e-9).point - v.back()).norm(), 0.0, 1e-9);
  EXPECT_EQ(path.sample(path.duration_s() + 1.0).point_velocity, Vec2::Zero());
}

TEST(Path, FilletArcIsTangentToBothSegmentsAtTheRightPoints) {
  // Right-angle corner at (5, 0) rounded with rho = 1: the arc runs from (4, 0) to (5, 1) around
  // the centre (4, 1).
  const fr::Path path(waypoint_config({{0, 0}, {5, 0}, {5, 5}}, false, 1.0));
  const double t_in = 4.0 / 0.5, t_out = (4.0 + kPi / 2) / 0.5;
  for (double eps : {-1e-9, 1e-9}) {
    EXPECT_NEAR((path.sample(t_in + eps).point - Vec2(4, 0)).norm(), 0.0, 1e-8);
    EXPECT_NEAR((path.sample(t_in + eps).point_velocity - Vec2(0.5, 0)).norm(), 0.0, 1e-8);
    EXPECT_NEAR((path.sample(t_out + eps).point - Vec2(5, 1)).norm(), 0.0, 1e-8);
    EXPECT_NEAR((path.sample(t_out + eps).point_velocity - Vec2(0, 0.5)).norm(), 0.0, 1e-8);
  }
  const fr::Reference mid = path.sample(0.5 * (t_in + t_out));
  EXPECT_NEAR((mid.point - Vec2(4, 1)).norm(), 1.0, 1e-12);
  // Left turn: the acceleration points at the centre.
  EXPECT_NEAR((mid.point + mid.point_acceleration / 0.25 - Vec2(4, 1)).norm(), 0.0, 1e-12);
}

TEST(Path, RightTurnFilletCurvesRight) {
  const fr::Path path(waypoint_config({{0, 0}, {5, 0}, {5, -5}}, false, 1.0));
  const fr::Reference mid = path.sample((4.0 + kPi / 4) / 0.5);
  EXPECT_NEAR((mid.point - Vec2(4, -1)).norm(), 1.0, 1e-12);
  EXPECT_NEAR((mid.point + mid.point_acceleration / 0.25 - Vec2(4, -1)).norm(), 0.0, 1e-12);
}

TEST(Path, LoopRepeatsWithPeriodDuration) {
  for (double rho : {0.0, 1.5}) {
    const fr::Path path(waypoint_config(square(), true, rho));
    EXPECT_NEAR(path.length_m(), 20.0 - 4 * (2 * rho - rho * kPi / 2), 1e-12);
    const double period = path.duration_s();
    for (double t = 0.013; t < period; t += 0.29) {
      const fr::Reference a = path.sample(t), b = path.sample(t + 3 * period);
      EXPECT_NEAR((a.point - b.point).norm(), 0.0, 1e-9) << t;
      EXPECT_NEAR((a.point_velocity - b.point_velocity).norm(), 0.0, 1e-9) << t;
      EXPECT_NEAR((a.point_acceleration - b.point_acceleration).norm(), 0.0, 1e-9) << t;
      EXPECT_NEAR(a.point_velocity.norm(), 0.5, 1e-12);
    }
    // The closing leg: the lap ends where it starts, moving the same way (C^1 across the seam
    // when filleted).
    const fr::Reference end = path.sample(period - 1e-7), start = path.sample(period + 1e-7);
    EXPECT_NEAR((end.point - start.point).norm(), 0.0, 1e-6);
    EXPECT_NEAR((start.point - path.start_point()).norm(), 0.0, 1e-6);
    if (rho > 0.0) {
      EXPECT_NEAR((end.point_velocity - start.point_velocity).norm(), 0.0, 1e-6);
    }
  }
  // A sharp loop starts at waypoints[0]; a closing duplicate of the first point changes nothing.
  const fr::Path closed(waypoint_config({{0, 0}, {5, 0}, {5, 5}, {0, 5}, {0, 0}}, true, 0.0));
  EXPECT_EQ(closed.start_point(), Vec2(0, 0));
  EXPECT_NEAR(closed.length_m(), 20.0, 1e-12);
}

TEST(Path, StartTimeHoldsTheFirstPoint) {
  for (PathType type : {PathType::waypoints, PathType::circle, PathType::figure8}) {
    fr::PathConfig c = waypoint_config(zigzag(), false, 0.5);
    c.type = type;
    if (c.type != PathType::waypoints) c.waypoints.clear();
    c.start_time = 2.0;
    c.phase = 0.3;
    const fr::Path path(c);
    for (double t : {-1.0, 0.0, 1.999}) {
      const fr::Reference r = path.sample(t);
      EXPECT_EQ(r.point, path.start_point()) << fleetform::to_string(type);
      EXPECT_EQ(r.point_velocity, Vec2::Zero()) << fleetform::to_string(type);
    }
    // Shifted in time: sample(start_time + tau) of this path == sample(tau) of the unshifted one.
    c.start_time = 0.0;
    const fr::Path unshifted(c);
    for (double tau : {0.1, 1.0, 7.3}) {
      EXPECT_NEAR((path.sample(2.0 + tau).point - unshifted.sample(tau).point).norm(), 0.0, 1e-12);
    }
    EXPECT_NEAR((path.sample(2.0 + 1e-9).point - path.start_point()).norm(), 0.0, 1e-8)
        << fleetform::to_string(type);
  }
}

TEST(Path, CircleIsAnalytic) {
  fr::PathConfig c;
  c.type = PathType::circle;
  c.center = Vec2(1, 2);
  c.radius = 3.0;
  c.speed = 0.5;
  c.phase = 0.5;
  const fr::Path ccw(c);
  EXPECT_NEAR(ccw.length_m(), 6 * kPi, 1e-12);
  EXPECT_NEAR(ccw.duration_s(), 12 * kPi, 1e-12);
  EXPECT_NEAR((ccw.start_point() - Vec2(1 + 3 * std::cos(0.5), 2 + 3 * std::sin(0.5))).norm(), 0,
              1e-12);
  c.clockwise = true;
  const fr::Path cw(c);
  for (double t = 0.1; t < 100.0; t += 0.7) {
    for (const fr::Path* p : {&ccw, &cw}) {
      const fr::Reference r = p->sample(t);
      EXPECT_NEAR((r.point - c.center).norm(), 3.0, 1e-12);
      EXPECT_NEAR(r.point_velocity.norm(), 0.5, 1e-12);
      EXPECT_NEAR(r.point_acceleration.norm(), 0.25 / 3.0, 1e-12);
    }
    // Direction: the angular momentum about the centre has the sign of the rotation.
    const fr::Reference a = ccw.sample(t), b = cw.sample(t);
    const Vec2 ra = a.point - c.center, rb = b.point - c.center;
    EXPECT_GT(ra.x() * a.point_velocity.y() - ra.y() * a.point_velocity.x(), 0.0);
    EXPECT_LT(rb.x() * b.point_velocity.y() - rb.y() * b.point_velocity.x(), 0.0);
  }
  // Periodic with period duration_s.
  EXPECT_NEAR((ccw.sample(5.0).point - ccw.sample(5.0 + 4 * ccw.duration_s()).point).norm(), 0.0,
              1e-9);
}

TEST(Path, Figure8MeanSpeedAndShape) {
  fr::PathConfig c;
  c.type = PathType::figure8;
  c.center = Vec2(-1, 1);
  c.radius = 2.0;
  c.speed = 0.4;
  const fr::Path path(c);
  // Lap length by brute-force polyline through many samples agrees with length_m().
  const int n = 200000;
  double poly = 0.0;
  Vec2 prev = path.sample(1e-12).point;
  for (int i = 1; i <= n; ++i) {
    const Vec2 p = path.sample(path.duration_s() * i / n).point;
    poly += (p - prev).norm();
    prev = p;
  }
  EXPECT_NEAR(poly, path.length_m(), 1e-6 * path.length_m());
  EXPECT_NEAR(path.duration_s() * 0.4, path.length_m(), 1e-12);
  // Shape: |x - cx| <= A, |y - cy| <= A/2, and the figure crosses itself at the centre.
  double max_x = 0.0, max_y = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const Vec2 d = path.sample(path.duration_s() * i / 1000.0 + 1e-9).point - c.center;
    max_x = std::max(max_x, std::abs(d.x()));
    max_y = std::max(max_y, std::abs(d.y()));
  }
  EXPECT_NEAR(max_x, 2.0, 1e-4);
  EXPECT_NEAR(max_y, 1.0, 1e-4);
  EXPECT_NEAR((path.sample(0.5 * path.duration_s()).point - c.center).norm(), 0.0, 1e-9);
  // Periodic.
  EXPECT_NEAR((path.sample(3.3).point - path.sample(3.3 + 2 * path.duration_s()).point).norm(), 0.0,
              1e-9);
}

TEST(Path, DerivativesMatchFiniteDifferences) {
  fr::PathConfig circle;
  circle.type = PathType::circle;
  circle.radius = 2.0;
  circle.speed = 0.7;
  circle.phase = 1.0;
  circle.clockwise = true;
  circle.start_time = 1.0;
  fr::PathConfig figure8 = circle;
  figure8.type = PathType::figure8;
  figure8.clockwise = false;
  for (const fr::PathConfig& c :
       {circle, figure8, waypoint_config(zigzag(), false, 0.0),
        waypoint_config(zigzag(), false, 1.0), waypoint_config(square(), true, 2.0)}) {
    SCOPED_TRACE(std::string(fleetform::to_string(c.type)) +
                 " corner_radius=" + std::to_string(c.corner_radius));
    const fr::Path path(c);
    expect_derivatives_match(path, 0.0, 2.5 * std::min(path.duration_s(), 100.0));
  }
}
