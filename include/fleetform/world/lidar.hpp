#pragma once
// A 2-D scanning lidar (docs/world.md), with ROS LaserScan's conventions: beam k points at
// angle_min + k * angle_increment relative to the heading, angle_min = -fov/2,
// angle_increment = fov/beams, counter-clockwise; a beam that hits nothing reads `range`
// (range_max). It ray-casts against the World and the other robots' bodies from the robot's pose
// (the axle centre), never seeing its own body.
#include <span>

#include "fleetform/common/config_error.hpp"
#include "fleetform/common/rng.hpp"
#include "fleetform/common/types.hpp"
#include "fleetform/world/bodies.hpp"
#include "fleetform/world/world.hpp"

namespace fleetform::world {

/// Keys as in a scenario's `lidar: {beams, fov_deg, range, range_noise, rate}`.
struct LidarConfig {
  int beams = 360;              // >= 1, <= 100,000
  double fov_deg = 360.0;       // (0, 360]
  double range_m = 8.0;         // range_max, m, > 0 and <= 1e6
  double range_noise_m = 0.01;  // std. dev. of the Gaussian range noise, m, >= 0
  double rate_hz = 10.0;        // scans per second, > 0 (the engine schedules the scans)
};

/// Every problem, keys `beams`, `fov_deg`, `range`, `range_noise`, `rate`.
ConfigErrors validate(const LidarConfig& config);

/// Angle of beam k relative to the heading, rad: -fov/2 + k fov/beams.
double beam_angle_rad(const LidarConfig& config, int beam);

/// One scan from pose (x, y, theta): ranges_out[k] = min(first hit of beam k in the world and in
/// `bodies` except body `own_body` (-1: none), range) plus N(0, range_noise^2) clamped to
/// [0, range]; a beam without a hit reads exactly `range`. One normal draw per beam whether or
/// not it hits, so the noise stream does not depend on the geometry. A pose inside an obstacle
/// reads 0 (plus clamped noise) on every beam. No allocation.
/// The ray casts are one fan per scan (World::raycast_fan, BodyIndex::raycast_fan): the same
/// ranges as World::raycast and BodyIndex::raycast per beam.
/// @pre ranges_out.size() == config.beams and validate(config) is empty
/// @throws std::invalid_argument otherwise.
void scan(const World& world, const BodyIndex& bodies, const Vec3& pose, int own_body,
          const LidarConfig& config, Rng& rng, std::span<double> ranges_out, FanScratch& scratch);
/// The same with the fans at a given SIMD level (the overload above uses simd_level()): the
/// same bytes at every level. @throws std::invalid_argument also when this CPU lacks `level`.
void scan(const World& world, const BodyIndex& bodies, const Vec3& pose, int own_body,
          const LidarConfig& config, Rng& rng, std::span<double> ranges_out, FanScratch& scratch,
          SimdLevel level);

/// The same with a scratch of the calling thread's own (allocated on a thread's first scan and
/// when a larger world or fleet needs more room; never otherwise).
void scan(const World& world, const BodyIndex& bodies, const Vec3& pose, int own_body,
          const LidarConfig& config, Rng& rng, std::span<double> ranges_out);

}  // namespace fleetform::world
