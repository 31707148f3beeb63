#include "fleetform/world/lidar.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fleetform::world {

ConfigErrors validate(const LidarConfig& c) {
  ConfigErrors errors;
  require(errors, c.beams >= 1 && c.beams <= 100000, "beams", "must be in [1, 100000]");
  require(errors, std::isfinite(c.fov_deg) && c.fov_deg > 0.0 && c.fov_deg <= 360.0, "fov_deg",
          "must be in (0, 360] degrees");
  require(errors, std::isfinite(c.range_m) && c.range_m > 0.0 && c.range_m <= 1e6, "range",
          "must be > 0 and <= 1e6 m");
  require(errors, std::isfinite(c.range_noise_m) && c.range_noise_m >= 0.0 && c.range_noise_m <= 1e6,
          "range_noise", "must be >= 0 and <= 1e6 m");
  require(errors, std::isfinite(c.rate_hz) && c.rate_hz > 0.0 && c.rate_hz <= 1e12, "rate",
          "must be > 0 (scans per second)");
  return errors;
}

double beam_angle_rad(const LidarConfig& config, int beam) {
  const double fov = config.fov_deg * kPi / 180.0;
  return -0.5 * fov + beam * (fov / config.beams);
}

void scan(const World& world, const BodyIndex& bodies, const Vec3& pose, int own_body,
          const LidarConfig& config, Rng& rng, std::span<double> ranges_out) {
  if (!validate(config).empty()) throw std::invalid_argument("scan: invalid LidarConfig");
  if (ranges_out.size() != static_cast<std::size_t>(config.beams)) {
    throw std::invalid_argument("scan: ranges_out holds " + std::to_string(ranges_out.size()) +
                                " values for " + std::to_string(config.beams) + " beams");
  }
  const Vec2 o = pose.head<2>();
  const double range = config.range_m;
  for (int k = 0; k < config.beams; ++k) {
    const double a = pose.z() + beam_angle_rad(config, k);
    const Vec2 d(std::cos(a), std::sin(a));
    double r = world.raycast(o, d, range);
    r = std::min(r, bodies.raycast(o, d, std::min(r, range), own_body));
    const double noise = config.range_noise_m > 0.0 ? rng.normal(0.0, config.range_noise_m) : 0.0;
    ranges_out[static_cast<std::size_t>(k)] = r <= range ? std::clamp(r + noise, 0.0, range) : range;
  }
}

}  // namespace fleetform::world
