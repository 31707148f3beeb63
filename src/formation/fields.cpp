#include "fleetform/formation/fields.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace fleetform::formation {

namespace {

// Circulation side: the slide keeps the side of the field's own tangential part t.u only when
// that part dominates the approach (|t.u| > fraction * c, field more than 45 degrees off the
// contact normal); otherwise it always turns counter-clockwise around the other body (vortex
// sense, t = e rotated by +90 degrees). Why not a small band: (1) with a look-ahead the
// evaluation point swings sideways while the robot turns, so with a 1e-3 |u| band the side
// flipped every few ticks (observed: n = 4 clustered, robot wobbling in place behind its
// neighbour); (2) two robots pushing into each other must pick opposite absolute directions to
// pass; "counter-clockwise around the other body" does that for both (e_ji = -e_ij), while a
// mix of per-robot rules made them slide together (observed with 0.25 and 0.5: n = 7 clustered
// never formed). With 1.0 the redirected tangential speed t.u + s c is never reversed and only
// reaches 0 exactly at t.u = -c.
constexpr double kCirculationTieFraction = 1.0;
// Relative round-off allowed in the holonomic filter's feasibility check (a projection onto one
// contact line leaves e . w ~ 1e-17 |v| rather than exactly 0).
constexpr double kFilterTolerance = 1e-12;

// Preconditions of the public functions are checked in every build type (an assert would vanish
// in Release): a pointer or size comparison per call keeps the hot path cheap, and the message is
// only built when a check fails.
void require_context(const FieldContext& ctx, const char* function) {
  if (ctx.config == nullptr || ctx.grid == nullptr) {
    throw std::invalid_argument(std::string(function) + ": ctx." +
                                (ctx.config == nullptr ? "config" : "grid") + " must not be null");
  }
}

/// `argument` must have `expected` elements (or none, when `may_be_empty`).
void require_size(std::size_t size, std::size_t expected, bool may_be_empty, const char* argument,
                  const char* expected_from, const char* function) {
  if (size == expected || (may_be_empty && size == 0)) return;
  throw std::invalid_argument(
      std::string(function) + ": " + argument + " has " + std::to_string(size) + " elements but " +
      expected_from + " has " + std::to_string(expected) +
      (may_be_empty ? " (pass it empty or with one element each)" : " (they must match)"));
}

std::uint64_t splitmix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

Vec2 unit_from_hash(std::uint64_t h) {
  const double angle = 2.0 * kPi * static_cast<double>(h >> 11) * 0x1.0p-53;
  return {std::cos(angle), std::sin(angle)};
}

double body_radius_of(const FieldContext& ctx, int id) {
  return ctx.body_radii_m.empty() ? ctx.body_radius_m
                                  : ctx.body_radii_m[static_cast<std::size_t>(id)];
}

bool pair_repulsive(const FieldContext& ctx, int id) {
  return ctx.pair_repulsive.empty() || ctx.pair_repulsive[static_cast<std::size_t>(id)] != 0;
}

// Query radius around q that covers both the sensing range and every body that could be within
// protection distance of this follower's body (see FieldContext::max_lookahead_m).
double query_radius(const FieldContext& ctx, const Vec2& q, const Vec2& axle, double own_radius) {
  const FormationConfig& cfg = *ctx.config;
  const double reach =
      (q - axle).norm() + ctx.max_lookahead_m + own_radius + ctx.body_radius_m + cfg.body_margin;
  return std::max(cfg.sensing_range, own_radius > 0.0 ? reach : 0.0);
}

/// The tie direction (a hash and a sin/cos) matters only when two points coincide, which almost
/// never happens: the loops over neighbours and obstacles pass it as a function, called only
/// then (computing it for every pair cost a tenth of the field). Same values as passing it.
template <class Tie>
void add_contact(FieldTerms& terms, const Vec2& own, const Vec2& other, const Tie& tie) {
  if (terms.contacts >= kMaxBodyContacts) return;
  const Vec2 d = own - other;
  const double r = d.norm();
  terms.contact_normals[static_cast<std::size_t>(terms.contacts++)] =
      r < kCoincident_m ? tie() : Vec2(d / r);
}

/// shell_field with a lazy tie (see add_contact).
template <class Tie>
Vec2 shell_field_lazy(const Vec2& p, const Vec2& c, double r0, double k, const Tie& tie) {
  const Vec2 d = p - c;
  const double r = d.norm();
  if (r >= r0) return Vec2::Zero();
  if (r < kCoincident_m) return k * r0 * tie();
  // Corrected eq. 25: one term, pointing away from c ((p - c) . u > 0).
  return k * (r0 - r) / r * d;
}

/// The shell law of a circle on the signed distance s to a surface (World::nearest):
/// u = k (r0 - s) n for s < r0, n the unit normal pointing out of the obstacle at p (away from the
/// nearest point outside, towards it inside), i.e. u = -grad 1/2 k (r0 - s)^2. Writes n.
template <class Tie>
Vec2 surface_shell(const Vec2& p, const world::NearestPoint& nearest, double r0, double k,
                   const Tie& tie, Vec2& normal) {
  const double s = nearest.signed_distance_m;
  if (!(s < r0)) return Vec2::Zero();  // also an empty world (+inf)
  const Vec2 d = p - nearest.point;
  const double r = d.norm();
  normal = r < kCoincident_m ? tie() : Vec2((s >= 0.0 ? 1.0 : -1.0) * d / r);
  return k * (r0 - s) * normal;
}

double surface_potential(const world::World& geometry, const Vec2& p, double r0, double k) {
  const double s = geometry.signed_distance(p);
  return s < r0 ? 0.5 * k * (r0 - s) * (r0 - s) : 0.0;
}

/// ring_field with a lazy tie (see add_contact).
template <class Tie>
Vec2 ring_field_lazy(const Vec2& p, const Vec2& c, double rho, double k, const Tie& tie) {
  const Vec2 d = p - c;
  const double r = d.norm();
  if (r < kCoincident_m) return k * rho * tie();  // limit of eq. 19 along the tie direction
  return -k * (r - rho) / r * d;                  // paper eq. 19 in (x, y)
}

Vec2 attraction_target_field(const FieldContext& ctx, int self_id, const Vec2& q,
                             const Vec2& centre, int slot) {
  const FormationConfig& cfg = *ctx.config;
  if (!ctx.path_points.empty()) {
    return slot_field(q, ctx.path_points[static_cast<std::size_t>(self_id)], cfg.attraction_gain);
  }
  if (slot >= 0) {
    const Vec2 s =
        slot_position(centre, ctx.target_radius_m, cfg.orientation, ctx.group_size, slot);
    return slot_field(q, s, cfg.attraction_gain);
  }
  return ring_field_lazy(q, centre, ctx.target_radius_m, cfg.attraction_gain,
                         [&] { return self_tie(self_id, 0); });
}

double attraction_target_potential(const FieldContext& ctx, int self_id, const Vec2& q, int slot) {
  const FormationConfig& cfg = *ctx.config;
  if (!ctx.path_points.empty()) {
    return slot_potential(q, ctx.path_points[static_cast<std::size_t>(self_id)],
                          cfg.attraction_gain);
  }
  if (slot >= 0) {
    const Vec2 s =
        slot_position(ctx.centre, ctx.target_radius_m, cfg.orientation, ctx.group_size, slot);
    return slot_potential(q, s, cfg.attraction_gain);
  }
  return ring_potential(q, ctx.centre, ctx.target_radius_m, cfg.attraction_gain);
}

// Body safety filter for a holonomic point: the exact Euclidean projection of v onto the cone
// {w : e_k . w >= 0 for every contact normal e_k} (no axle approaches any contact). In 2-D the
// projection is v itself, its projection onto one contact line, or the apex 0 -- whichever is
// feasible and closest. (Projecting contact by contact is not enough: with two normals more than
// 90 degrees apart the second projection can re-create an approach to the first contact.)
Vec2 project_holonomic(const Vec2& v, std::span<const Vec2> normals) {
  auto feasible = [&](const Vec2& w) {
    for (const Vec2& e : normals) {
      if (e.dot(w) < -kFilterTolerance * v.norm()) return false;
    }
    return true;
  };
  if (feasible(v)) return v;
  Vec2 best = Vec2::Zero();
  double best_distance2 = v.squaredNorm();
  for (const Vec2& e : normals) {
    const double along = e.dot(v);
    if (along >= 0.0) continue;
    const Vec2 w = v - along * e;
    const double distance2 = (v - w).squaredNorm();
    if (distance2 < best_distance2 && feasible(w)) {
      best = w;
      best_distance2 = distance2;
    }
  }
  return best;
}

// Body safety filter under the look-ahead law: the axle moves as h (h . v), so contact k is
// approached iff (e_k . h)(h . v) < 0; then the along-heading part is removed (the robot only
// turns), which satisfies every contact at once.
Vec2 project_nonholonomic(const Vec2& v, const Vec2& h, std::span<const Vec2> normals) {
  const double forward = h.dot(v);
  for (const Vec2& e : normals) {
    if (e.dot(h) * forward < 0.0) return v - forward * h;
  }
  return v;
}

// Walking around a stopped robot (FieldContext::halted_bodies). Its disc sits wherever the robot
// happened to stop -- on the old ring, and then inside the moving formation, which drives over
// it -- so the attraction of a follower on the far side points straight through it. The contact
// circulation and safety filter of desired_point_velocity act only inside the body contact
// distance, and there (observed with 6 followers re-forming around a stopped one) a follower
// level with the disc came to rest on the edge of the contact zone: inside, the filter let it
// only turn away; outside, the field turned it back towards the disc and drove it in again; it
// was dragged along behind the stopped body for 30 s. So the part of the field pointing into the
// disc is removed, and re-issued along the tangent, already on the zone of control points whose
// axle could touch the disc (|q - c| < r_o + r_i + body_margin + |q - a_i|): the follower
// approaches the contact zone sliding, never head-on. The slide takes the short way round (the
// side of the field's own tangential part; exactly head-on, counter-clockwise). With the disc
// inside this zone no inward motion is left, so the follower keeps that distance from it while
// it passes (2 m with the defaults), which the 5 % rule tolerates once the moving formation has
// left the disc behind. Returns the new field.
Vec2 around_halted_bodies(const FieldContext& ctx, const Vec2& q, const Vec2& axle,
                          double own_radius, Vec2 u) {
  const double reach_extra = own_radius + ctx.config->body_margin + (q - axle).norm();
  for (const CircleObstacle& o : ctx.halted_bodies) {
    const double zone = o.radius_m + reach_extra;
    const Vec2 d = q - o.center;
    const double r = d.norm();
    if (r >= zone || r < kCoincident_m) continue;
    const Vec2 n = d / r;
    const double approach = -n.dot(u);
    if (!(approach > 0.0)) continue;
    const Vec2 t(-n.y(), n.x());
    u += approach * n + (t.dot(u) < 0.0 ? -approach : approach) * t;
  }
  return u;
}

}  // namespace

double ring_potential(const Vec2& p, const Vec2& c, double rho, double k) {
  const double e = (p - c).norm() - rho;
  return 0.5 * k * e * e;  // paper eq. 14
}

Vec2 ring_field(const Vec2& p, const Vec2& c, double rho, double k, const Vec2& tie) {
  return ring_field_lazy(p, c, rho, k, [&] { return tie; });
}

double shell_potential(const Vec2& p, const Vec2& c, double r0, double k) {
  const double r = (p - c).norm();
  if (r >= r0) return 0.0;
  const double e = r0 - r;
  return 0.5 * k * e * e;  // paper eq. 21
}

Vec2 shell_field(const Vec2& p, const Vec2& c, double r0, double k, const Vec2& tie) {
  return shell_field_lazy(p, c, r0, k, [&] { return tie; });
}

double slot_potential(const Vec2& p, const Vec2& s, double k) {
  return 0.5 * k * (p - s).squaredNorm();
}

Vec2 slot_field(const Vec2& p, const Vec2& s, double k) {
  return -k * (p - s);
}

Vec2 self_tie(int id, std::uint64_t salt) {
  return unit_from_hash(splitmix64(static_cast<std::uint64_t>(static_cast<std::uint32_t>(id)) *
                                       0xD1B54A32D192ED03ULL ^
                                   splitmix64(salt)));
}

Vec2 pair_tie(int i, int j) {
  const auto lo = static_cast<std::uint64_t>(static_cast<std::uint32_t>(std::min(i, j)));
  const auto hi = static_cast<std::uint64_t>(static_cast<std::uint32_t>(std::max(i, j)));
  const Vec2 dir = unit_from_hash(splitmix64((lo << 32) ^ hi ^ 0xA5A5A5A5ULL));
  return i <= j ? dir : Vec2(-dir);
}

Vec2 saturate(const Vec2& v, double max_speed) {
  const double speed = v.norm();
  if (speed <= max_speed || !(speed > 0.0)) return v;
  return v * (max_speed / speed);
}

Vec2 slot_position(const Vec2& centre, double rho, double orientation_rad, int n, int k) {
  const double angle = orientation_rad + 2.0 * kPi * k / std::max(n, 1);
  return centre + rho * Vec2(std::cos(angle), std::sin(angle));
}

FieldTerms follower_field(const FieldContext& ctx, int self_id, const Vec2& q, const Vec2& axle,
                          int slot, Rng* noise) {
  require_context(ctx, "follower_field");
  const FormationConfig& cfg = *ctx.config;
  const double sigma = cfg.sensing_noise;
  const bool noisy = noise != nullptr && sigma > 0.0;
  auto measurement_noise = [&]() -> Vec2 {
    if (!noisy) return Vec2::Zero();
    const double nx = noise->normal(0.0, sigma);
    const double ny = noise->normal(0.0, sigma);
    return {nx, ny};
  };

  FieldTerms terms;
  // Centre: measured relative to q like any neighbour (the leader is sensed).
  const Vec2 centre = ctx.centre + measurement_noise();
  terms.attraction = attraction_target_field(ctx, self_id, q, centre, slot);
  terms.leader = shell_field_lazy(q, centre, cfg.leader_safety_fraction * ctx.target_radius_m,
                                  cfg.leader_repulsion_gain, [&] { return self_tie(self_id, 0); });

  const double own_radius = body_radius_of(ctx, self_id);
  // Obstacles are known circles (map), not measured: control point kept delta off the surface,
  // and the body disc kept body_margin off it. Stopped robots are such circles too.
  auto add_obstacle = [&](const CircleObstacle& o, std::uint64_t salt) {
    const auto tie = [&] { return self_tie(self_id, salt); };
    terms.obstacle += shell_field_lazy(q, o.center, o.radius_m + cfg.obstacle_safety_distance,
                                       cfg.obstacle_repulsion_gain, tie);
    if (own_radius > 0.0) {
      const double reach = o.radius_m + own_radius + cfg.body_margin;
      if ((axle - o.center).squaredNorm() < reach * reach) {
        terms.body += shell_field_lazy(axle, o.center, reach, cfg.body_repulsion_gain, tie);
        add_contact(terms, axle, o.center, tie);
      }
    }
  };
  for (std::size_t k = 0; k < ctx.obstacles.size(); ++k) add_obstacle(ctx.obstacles[k], k + 1);
  for (std::size_t k = 0; k < ctx.halted_bodies.size(); ++k) {
    add_obstacle(ctx.halted_bodies[k], ctx.obstacles.size() + k + 1);
  }
  if (ctx.geometry) {  // polygons, walls, bounds, map: the nearest surface point of all of them
    const std::uint64_t salt = ctx.obstacles.size() + ctx.halted_bodies.size() + 1;
    const auto tie = [&] { return self_tie(self_id, salt); };
    Vec2 normal;
    terms.obstacle += surface_shell(q, ctx.geometry->nearest(q), cfg.obstacle_safety_distance,
                                    cfg.obstacle_repulsion_gain, tie, normal);
    if (own_radius > 0.0) {
      const world::NearestPoint body = ctx.geometry->nearest(axle);
      const double reach = own_radius + cfg.body_margin;
      if (body.signed_distance_m < reach) {
        terms.body += surface_shell(axle, body, reach, cfg.body_repulsion_gain, tie, normal);
        if (terms.contacts < kMaxBodyContacts) {
          terms.contact_normals[static_cast<std::size_t>(terms.contacts++)] = normal;
        }
      }
    }
  }

  const double sensing2 = cfg.sensing_range * cfg.sensing_range;
  const double spacing = spacing_in_force(ctx);
  ctx.grid->for_each_within(q, query_radius(ctx, q, axle, own_radius), [&](int j, const Vec2& pj) {
    if (j == self_id) return;
    const Vec2 n = measurement_noise();  // one measurement of robot j's position
    const auto tie = [&] { return pair_tie(self_id, j); };
    if (pair_repulsive(ctx, j) && (pj - q).squaredNorm() <= sensing2) {
      terms.repulsion += shell_field_lazy(q, pj + n, spacing, cfg.repulsion_gain, tie);
    }
    const double rj = body_radius_of(ctx, j);
    if (own_radius > 0.0 && rj > 0.0) {
      const Vec2 aj = ctx.axles[static_cast<std::size_t>(j)] + n;
      const double reach = own_radius + rj + cfg.body_margin;
      if ((axle - aj).squaredNorm() < reach * reach) {
        terms.body += shell_field_lazy(axle, aj, reach, cfg.body_repulsion_gain, tie);
        add_contact(terms, axle, aj, tie);
      }
    }
  });
  return terms;
}

Vec2 desired_point_velocity(const FieldContext& ctx, int self_id, const Vec2& q, const Vec2& axle,
                            int slot, Rng* noise) {
  require_context(ctx, "desired_point_velocity");
  const FieldTerms terms = follower_field(ctx, self_id, q, axle, slot, noise);
  const std::span<const Vec2> normals(terms.contact_normals.data(),
                                      static_cast<std::size_t>(terms.contacts));
  Vec2 u = ctx.centre_velocity + terms.attraction + terms.repulsion + terms.leader + terms.obstacle;
  if (!ctx.halted_bodies.empty())
    u = around_halted_bodies(ctx, q, axle, body_radius_of(ctx, self_id), u);
  // Circulation (docs/design.md §4.3): a safety filter that only removes the approach
  // turns a contact into a local minimum -- the attraction is radial, so a follower radially
  // outside the ring behind a neighbour's body has its whole field pointing into the contact, the
  // filter removes it and nothing is left to move it sideways (observed: clustered starts of
  // n = 4, 5 stuck for good 1 m outside the ring). The speed c_k = -e_k . u with which the field
  // pushes into contact k is therefore re-issued as a slide of the same speed along the contact
  // tangent t_k (perpendicular to e_k), i.e. around the other body; the side is chosen as
  // explained at kCirculationTieFraction (counter-clockwise around the other body unless the
  // field's own tangential part dominates). In the deadlock geometry (follower radially outside,
  // directly behind its neighbour) this is counter-clockwise around the formation centre for
  // every blocked follower. The term is non-zero only when the field points into a contact, so
  // the regular polygon (no contacts) stays an exact equilibrium.
  Vec2 circulation = Vec2::Zero();
  for (const Vec2& e : normals) {
    const double approach = -e.dot(u);
    if (!(approach > 0.0)) continue;
    const Vec2 t(-e.y(), e.x());  // e rotated by +90 degrees
    const double along = t.dot(u);
    const double side =
        std::abs(along) > kCirculationTieFraction * approach ? (along > 0.0 ? 1.0 : -1.0) : 1.0;
    circulation += (side * approach) * t;
  }
  // The point velocity itself must not point into any contact (else a robot under the look-ahead
  // law just turns until its heading is the blocked direction and stops again: observed), so the
  // redirected field is projected onto the feasible cone; for a robot with a look-ahead the
  // heading filter then removes any along-heading motion that would still move its axle into a
  // contact while it turns towards the slide direction.
  const Vec2 slide = project_holonomic(u + circulation, normals);
  const Vec2 forward = ctx.control_points[static_cast<std::size_t>(self_id)] - axle;
  const double d = forward.norm();
  const Vec2 filtered =
      d > kCoincident_m ? project_nonholonomic(slide, forward / d, normals) : slide;
  return saturate(filtered + terms.body, ctx.config->max_speed);
}

void desired_point_velocities(const FieldContext& ctx, std::span<const int> follower_ids,
                              std::span<const Vec2> eval_points, std::span<const int> slots,
                              std::span<Vec2> out, Rng* noise) {
  const char* function = "desired_point_velocities";
  require_context(ctx, function);
  require_size(out.size(), follower_ids.size(), false, "out", "follower_ids", function);
  require_size(eval_points.size(), follower_ids.size(), true, "eval_points", "follower_ids",
               function);
  require_size(slots.size(), follower_ids.size(), true, "slots", "follower_ids", function);
  for (std::size_t k = 0; k < follower_ids.size(); ++k) {
    const int id = follower_ids[k];
    const auto i = static_cast<std::size_t>(id);
    const Vec2& q = eval_points.empty() ? ctx.control_points[i] : eval_points[k];
    const int slot = slots.empty() ? -1 : slots[k];
    out[k] = desired_point_velocity(ctx, id, q, ctx.axles[i], slot, noise);
  }
}

double follower_potential(const FieldContext& ctx, int self_id, const Vec2& q, int slot) {
  require_context(ctx, "follower_potential");
  const FormationConfig& cfg = *ctx.config;
  double v = attraction_target_potential(ctx, self_id, q, slot);
  v += shell_potential(q, ctx.centre, cfg.leader_safety_fraction * ctx.target_radius_m,
                       cfg.leader_repulsion_gain);
  for (const auto& list : {ctx.obstacles, ctx.halted_bodies}) {
    for (const CircleObstacle& o : list) {
      v += shell_potential(q, o.center, o.radius_m + cfg.obstacle_safety_distance,
                           cfg.obstacle_repulsion_gain);
    }
  }
  if (ctx.geometry) {
    v += surface_potential(*ctx.geometry, q, cfg.obstacle_safety_distance,
                           cfg.obstacle_repulsion_gain);
  }
  const double sensing2 = cfg.sensing_range * cfg.sensing_range;
  ctx.grid->for_each_within(q, cfg.sensing_range, [&](int j, const Vec2& pj) {
    if (j == self_id || !pair_repulsive(ctx, j) || (pj - q).squaredNorm() > sensing2) return;
    v += shell_potential(q, pj, spacing_in_force(ctx), cfg.repulsion_gain);
  });
  return v;
}

double body_potential(const FieldContext& ctx, int self_id, const Vec2& q, const Vec2& axle) {
  require_context(ctx, "body_potential");
  const FormationConfig& cfg = *ctx.config;
  const double own_radius = body_radius_of(ctx, self_id);
  if (own_radius <= 0.0) return 0.0;
  double v = 0.0;
  for (const auto& list : {ctx.obstacles, ctx.halted_bodies}) {
    for (const CircleObstacle& o : list) {
      v += shell_potential(axle, o.center, o.radius_m + own_radius + cfg.body_margin,
                           cfg.body_repulsion_gain);
    }
  }
  if (ctx.geometry) {
    v += surface_potential(*ctx.geometry, axle, own_radius + cfg.body_margin,
                           cfg.body_repulsion_gain);
  }
  ctx.grid->for_each_within(q, query_radius(ctx, q, axle, own_radius), [&](int j, const Vec2&) {
    const double rj = body_radius_of(ctx, j);
    if (j == self_id || rj <= 0.0) return;
    v += shell_potential(axle, ctx.axles[static_cast<std::size_t>(j)],
                         own_radius + rj + cfg.body_margin, cfg.body_repulsion_gain);
  });
  return v;
}

void assign_slots(std::span<const Vec2> points, const Vec2& centre, double rho,
                  double orientation_rad, std::span<int> out) {
  const std::size_t n = points.size();
  require_size(out.size(), n, false, "out", "points", "assign_slots");
  if (n == 0) return;
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::vector<double> angle(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 d = points[k] - centre;
    angle[k] = wrap_angle(std::atan2(d.y(), d.x()) - orientation_rad);
  }
  // Stable: ties (e.g. coincident starts) keep index order, so the result is deterministic.
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return angle[a] < angle[b]; });
  const int count = static_cast<int>(n);
  double best_cost = 0.0;
  std::size_t best_shift = 0;
  for (std::size_t shift = 0; shift < n; ++shift) {
    double cost = 0.0;
    for (std::size_t m = 0; m < n; ++m) {
      const int slot = static_cast<int>((m + shift) % n);
      cost += (points[order[m]] - slot_position(centre, rho, orientation_rad, count, slot))
                  .squaredNorm();
    }
    if (shift == 0 || cost < best_cost) {
      best_cost = cost;
      best_shift = shift;
    }
  }
  for (std::size_t m = 0; m < n; ++m) {
    out[order[m]] = static_cast<int>((m + best_shift) % n);
  }
}

}  // namespace fleetform::formation
