#include "fleetform/world/lidar.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "fleetform/common/ziggurat.hpp"

namespace fleetform::world {

namespace {

struct Check {
  bool ok;
  const char* key;
  const char* message;
};

// The checks of validate(), also run by every scan without building strings (no allocation).
std::array<Check, 5> checks(const LidarConfig& c) {
  return {{{c.beams >= 1 && c.beams <= 100000, "beams", "must be in [1, 100000]"},
           {std::isfinite(c.fov_deg) && c.fov_deg > 0.0 && c.fov_deg <= 360.0, "fov_deg",
            "must be in (0, 360] degrees"},
           {std::isfinite(c.range_m) && c.range_m > 0.0 && c.range_m <= 1e6, "range",
            "must be > 0 and <= 1e6 m"},
           {std::isfinite(c.range_noise_m) && c.range_noise_m >= 0.0 && c.range_noise_m <= 1e6,
            "range_noise", "must be >= 0 and <= 1e6 m"},
           {std::isfinite(c.rate_hz) && c.rate_hz > 0.0 && c.rate_hz <= 1e12, "rate",
            "must be > 0 (scans per second)"}}};
}

}  // namespace

ConfigErrors validate(const LidarConfig& c) {
  ConfigErrors errors;
  for (const Check& k : checks(c)) require(errors, k.ok, k.key, k.message);
  return errors;
}

double beam_angle_rad(const LidarConfig& config, int beam) {
  const double fov = config.fov_deg * kPi / 180.0;
  return -0.5 * fov + beam * (fov / config.beams);
}

void scan(const World& world, const BodyIndex& bodies, const Vec3& pose, int own_body,
          const LidarConfig& config, Rng& rng, std::span<double> ranges_out, FanScratch& scratch) {
  scan(world, bodies, pose, own_body, config, rng, ranges_out, scratch, simd_level());
}

void scan(const World& world, const BodyIndex& bodies, const Vec3& pose, int own_body,
          const LidarConfig& config, Rng& rng, std::span<double> ranges_out, FanScratch& scratch,
          SimdLevel level) {
  for (const Check& k : checks(config)) {
    if (!k.ok) throw std::invalid_argument(std::string("scan: lidar ") + k.key + ": " + k.message);
  }
  if (ranges_out.size() != static_cast<std::size_t>(config.beams)) {
    throw std::invalid_argument("scan: ranges_out holds " + std::to_string(ranges_out.size()) +
                                " values for " + std::to_string(config.beams) + " beams");
  }
  const double range = config.range_m;
  RayFan fan;
  fan.origin = pose.head<2>();
  // The heading wrapped into [-pi, pi], so that the arcs (within [-2 pi, pi]) are a few steps
  // from the first beam (for_each_beam_in_arc).
  const double heading = wrap_angle(pose.z());
  const double first_offset = beam_angle_rad(config, 0);
  fan.first_angle_rad = heading + first_offset;
  fan.increment_rad = config.fov_deg * kPi / 180.0 / config.beams;
  fan.beams = config.beams;
  fan.max_range_m = range;
  prepare_rotated_directions(fan, heading, first_offset, scratch);
  // scratch.directions is read while the fans reuse the rest of the scratch.
  const std::span<const Vec2> directions(scratch.directions);
  world.raycast_fan(fan, directions, scratch, ranges_out, level);
  bodies.raycast_fan(fan, directions, own_body, scratch, ranges_out, level);
  // One ziggurat draw per beam, hit or not, so the stream does not depend on the geometry.
  const double sigma = config.range_noise_m;
  for (double& r : ranges_out) {
    const double noise = sigma > 0.0 ? sigma * ziggurat_normal(rng) : 0.0;
    r = r <= range ? std::clamp(r + noise, 0.0, range) : range;
  }
}

void scan(const World& world, const BodyIndex& bodies, const Vec3& pose, int own_body,
          const LidarConfig& config, Rng& rng, std::span<double> ranges_out) {
  thread_local FanScratch scratch;
  scan(world, bodies, pose, own_body, config, rng, ranges_out, scratch);
}

}  // namespace fleetform::world
