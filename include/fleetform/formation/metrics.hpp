#pragma once
// Formation metrics (docs/design.md §4.7 and §6). Radius and spacing errors use TRUE control
// points of one group's followers and the true centre; spacing is measured between angular
// neighbours around the centre; "in formation" means every radius error < 5 % of rho and every
// spacing error < 5 % of L. Body distances are between axle centres of all robots; a collision is
// two body discs overlapping, counted once per contact event (a pair that newly overlaps).
// Per tick cost: O(n log n) for the angular sort, O(n) for the grid-based body checks; no
// allocation after the first tick with a given robot count.
#include <cstdint>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include "fleetform/common/range_runner.hpp"
#include "fleetform/common/types.hpp"
#include "fleetform/formation/neighbor_grid.hpp"

namespace fleetform::formation {

/// One tick of one group.
struct FormationSample {
  double radius_error_rms_m = 0.0;   // sqrt(mean_i (R_ci - rho)^2)
  double radius_error_max_m = 0.0;   // max_i |R_ci - rho|
  double spacing_error_max_m = 0.0;  // max over angular-neighbour pairs of |dist - L|
  bool in_formation = false;
};

/// Geometry errors of one group at one tick. `scratch` is reused between calls (no allocation
/// once it has grown to n). n = 1: no spacing (error 0); n = 2: the one pair; n >= 3: the n pairs
/// of consecutive followers in angle around the centre.
struct FormationMeasure {
  FormationMeasure() = default;
  FormationMeasure(double target_radius, double spacing, double tolerance = 0.05)
      : target_radius_m(target_radius), spacing_m(spacing), tolerance_fraction(tolerance) {}

  double target_radius_m = 0.0;      // rho (m)
  double spacing_m = 0.0;            // L (m)
  double tolerance_fraction = 0.05;  // docs/design.md §4.7: 5 %
  /// Errors (m) of the followers' control points (m) around `centre` (m). Allocates, and may throw
  /// std::bad_alloc, only while the scratch grows. @pre target_radius_m > 0 and, for n >= 2,
  /// spacing_m > 0 (else the sample is never in formation).
  FormationSample measure(std::span<const Vec2> follower_points, const Vec2& centre);

 private:
  std::vector<std::pair<double, int>> by_angle_;
};

/// Accumulates one group's samples over a run (feed every log tick, in time order).
class FormationTracker {
 public:
  FormationTracker(double target_radius_m, double spacing_m, double tolerance_fraction = 0.05);

  /// Measures and records the tick at time t_s (s, non-decreasing); returns the tick's sample.
  /// Throws only std::bad_alloc, as measure().
  FormationSample add(double t_s, std::span<const Vec2> follower_points, const Vec2& centre);

  /// Start of the final unbroken in-formation stretch (s); NaN if not in formation at the last tick
  /// (JSON null). Never formed -> NaN.
  double time_to_formation_s() const;
  /// RMS of the radius errors (m) over all followers and the ticks from time_to_formation_s to the
  /// end -- the accuracy while holding formation. If the run ends out of formation, over the
  /// whole run instead (time_to_formation_s is then NaN, which flags it).
  double radius_error_rms_m() const;
  /// RMS over every tick of the run.
  double radius_error_rms_whole_run_m() const;
  /// The polygon changes (a robot failed or joined): later ticks are measured against the new
  /// radius, and the in-formation stretch starts afresh. @pre target_radius_m > 0.
  void set_target_radius(double target_radius_m);
  /// The same when the polygon is scaled (formation.adapt): radius and spacing both change.
  /// @pre target_radius_m > 0, spacing_m > 0.
  void set_polygon(double target_radius_m, double spacing_m);
  double target_radius_m() const { return measure_.target_radius_m; }
  /// Values at the last tick (0 before any tick).
  const FormationSample& last() const { return last_; }
  std::size_t ticks() const { return ticks_; }

 private:
  FormationMeasure measure_;
  FormationSample last_;
  std::size_t ticks_ = 0;
  double sum_sq_all_ = 0.0;
  std::size_t count_all_ = 0;
  double sum_sq_streak_ = 0.0;  // since the current in-formation stretch began
  std::size_t count_streak_ = 0;
  double streak_start_s_ = std::numeric_limits<double>::quiet_NaN();
};

/// Minimum axle-centre distance and body contacts among all robots (all groups and leaders).
class ContactMonitor {
 public:
  /// robots: number of robots; body radii are passed per tick (0 = no body, e.g. virtual leader)
  /// and must not exceed max_body_radius_m (m), which sizes the grid cells. Reserves for `robots`.
  ContactMonitor(std::size_t robots, double max_body_radius_m);

  struct Tick {
    double min_distance_m = std::numeric_limits<double>::infinity();  // over pairs of bodies
    int overlapping_pairs = 0;
    int new_contacts = 0;  // pairs overlapping now that did not overlap at the previous tick
  };

  /// Axle centres (m) and body radii (m, 0 = no body) by robot. min distance counts pairs where
  /// both robots have a body (> 0); with fewer than two such robots it is +inf.
  /// @pre every radius <= max_body_radius_m (else overlaps of larger bodies may be missed).
  /// With a `runner`, the pair search runs in its chunks (fixed runs of kChunkRobots robots,
  /// each with its own closest distance, combined in chunk order): the same result for any
  /// runner, or none (serial).
  /// @throws std::invalid_argument if body_radii_m.size() != axles.size().
  Tick add(std::span<const Vec2> axles, std::span<const double> body_radii_m,
           const RangeRunner* runner = nullptr);

  /// Robots per chunk of the pair search.
  static constexpr std::size_t kChunkRobots = 128;

  double min_distance_m() const { return min_distance_m_; }  // over the whole run
  int collisions() const { return collisions_; }             // contact events over the run
  const Tick& last() const { return last_; }

 private:
  double max_body_radius_m_;
  NeighborGrid grid_;
  std::vector<std::pair<int, int>> overlapping_;       // sorted (i < j), this tick
  std::vector<std::pair<int, int>> prev_overlapping_;  // previous tick
  std::vector<std::pair<double, int>> by_x_;           // fallback closest-pair sweep
  // Per chunk of the pair search: the least squared distance and whether it has overlaps.
  std::vector<double> chunk_best2_;
  std::vector<std::uint8_t> chunk_overlaps_;
  /// Robots [begin, end): the least squared distance to a later robot's body within the cell
  /// size; appends the overlapping pairs to overlapping_ when `collect`, else only says whether
  /// there is one (through `any_overlap`).
  double scan(std::span<const Vec2> axles, std::span<const double> radii, std::size_t begin,
              std::size_t end, bool collect, bool& any_overlap);
  double min_distance_m_ = std::numeric_limits<double>::infinity();
  int collisions_ = 0;
  Tick last_;
};

}  // namespace fleetform::formation
