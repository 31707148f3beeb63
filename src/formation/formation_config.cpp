#include "fleetform/formation/formation_config.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "fleetform/common/types.hpp"

namespace fleetform::formation {

bool parse_reference_mode(std::string_view text, ReferenceMode& out) {
  return parse_enum(text, out);
}

namespace {

// Minimal "{}" substitution (no <format> in GCC 12, and this library does not link fmt).
std::string to_text(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}
std::string to_text(int value) {
  return std::to_string(value);
}

void format_into(std::string& out, std::string_view pattern) {
  out.append(pattern);
}

template <class T, class... Rest>
void format_into(std::string& out, std::string_view pattern, const T& value, const Rest&... rest) {
  const std::size_t at = pattern.find("{}");
  if (at == std::string_view::npos) {
    out.append(pattern);
    return;
  }
  out.append(pattern.substr(0, at));
  out.append(to_text(value));
  format_into(out, pattern.substr(at + 2), rest...);
}

template <class... Args>
std::string format(std::string_view pattern, const Args&... args) {
  std::string out;
  format_into(out, pattern, args...);
  return out;
}

void require_positive(ConfigErrors& errors, const char* key, double value) {
  if (!std::isfinite(value) || value <= 0.0) {
    errors.push_back({key, format("must be a finite number > 0, got {}", value)});
  }
}

void require_non_negative(ConfigErrors& errors, const char* key, double value) {
  if (!std::isfinite(value) || value < 0.0) {
    errors.push_back({key, format("must be a finite number >= 0, got {}", value)});
  }
}

}  // namespace

void AdaptConfig::validate(ConfigErrors& errors) const {
  require_positive(errors, "min_radius", min_radius);
  require_non_negative(errors, "margin", margin);
  require_positive(errors, "regrow_rate", regrow_rate);
  require_non_negative(errors, "ahead", ahead);
  require_non_negative(errors, "behind", behind);
  require_positive(errors, "column_spacing", column_spacing);
  require_non_negative(errors, "column_hold", column_hold);
}

void FormationConfig::validate(ConfigErrors& errors) const {
  require_positive(errors, "spacing", spacing);
  require_positive(errors, "sensing_range", sensing_range);
  // Paper section 2.2: neighbours L apart must see each other.
  if (std::isfinite(spacing) && std::isfinite(sensing_range) && spacing > sensing_range) {
    errors.push_back({"spacing", format("spacing L = {} m exceeds sensing_range S_r = {} m; "
                                        "neighbours must be within sensing range (L <= S_r)",
                                        spacing, sensing_range)});
  }
  // K_c = 0 would leave the ring without any restoring force.
  require_positive(errors, "attraction_gain", attraction_gain);
  require_non_negative(errors, "repulsion_gain", repulsion_gain);
  // The leader's zone must stay inside the ring, otherwise the polygon is not an equilibrium.
  if (!std::isfinite(leader_safety_fraction) || leader_safety_fraction < 0.0 ||
      leader_safety_fraction >= 1.0) {
    errors.push_back({"leader_safety_fraction",
                      format("must be in [0, 1) (a fraction of the target radius rho; the "
                             "leader's zone must lie inside the ring), got {}",
                             leader_safety_fraction)});
  }
  require_non_negative(errors, "leader_repulsion_gain", leader_repulsion_gain);
  require_non_negative(errors, "obstacle_safety_distance", obstacle_safety_distance);
  require_non_negative(errors, "obstacle_repulsion_gain", obstacle_repulsion_gain);
  require_positive(errors, "max_speed", max_speed);
  require_non_negative(errors, "sensing_noise", sensing_noise);
  require_non_negative(errors, "body_margin", body_margin);
  require_non_negative(errors, "body_repulsion_gain", body_repulsion_gain);
  if (!std::isfinite(orientation)) {
    errors.push_back({"orientation", format("must be a finite angle in rad, got {}", orientation)});
  }
  ConfigErrors adapt_errors;
  adapt.validate(adapt_errors);
  for (ConfigError& e : adapt_errors) errors.push_back({"adapt." + e.key, std::move(e.message)});
}

double target_radius(double spacing_m, int followers) {
  if (followers < 1) return 0.0;
  if (followers == 1) return spacing_m;
  return spacing_m / (2.0 * std::sin(kPi / followers));  // paper eq. 13
}

void validate_geometry(const FormationConfig& config, int followers, double body_radius_m,
                       double lookahead_m, ConfigErrors& errors) {
  validate_geometry(config, followers, body_radius_m, lookahead_m, body_radius_m, errors);
}

void validate_geometry(const FormationConfig& config, int followers, double body_radius_m,
                       double lookahead_m, double leader_body_radius_m, ConfigErrors& errors) {
  if (followers < 1) {
    errors.push_back(
        {"followers", format("a formation needs at least one follower, got {}", followers)});
    return;
  }
  if (!std::isfinite(body_radius_m) || body_radius_m < 0.0) {
    errors.push_back(
        {"body_radius", format("must be a finite number >= 0, got {}", body_radius_m)});
    return;
  }
  if (!std::isfinite(leader_body_radius_m) || leader_body_radius_m < 0.0) {
    errors.push_back({"body_radius", format("leader body radius must be a finite number "
                                            ">= 0, got {}",
                                            leader_body_radius_m)});
    return;
  }
  if (!std::isfinite(lookahead_m) || lookahead_m < 0.0) {
    errors.push_back({"lookahead", format("must be a finite number >= 0, got {}", lookahead_m)});
    return;
  }
  const double spacing = config.spacing;
  const double margin = config.body_margin;
  if (!std::isfinite(spacing) || spacing <= 0.0 || !std::isfinite(margin) || margin < 0.0) {
    return;  // reported by FormationConfig::validate
  }
  // Followers are only neighbours of each other when there are at least two of them.
  const double follower_gap = 2.0 * body_radius_m + margin;
  // A small tolerance admits spacings exactly at the bound (1.2 vs 2*0.55 + 0.1 in floating point).
  constexpr double kTolerance = 1e-9;
  if (followers >= 2 && spacing < follower_gap - kTolerance) {
    errors.push_back(
        {"spacing",
         format("spacing L = {} m cannot fit the robots: two neighbouring followers' bodies "
                "(radius {} m each) plus body_margin {} m need L >= {} m even when all robots "
                "share one heading (facing away from each other their axles are only "
                "L - 2d = {} m apart, d = {} m)",
                spacing, body_radius_m, margin, follower_gap, spacing - 2.0 * lookahead_m,
                lookahead_m)});
  }
  if (leader_body_radius_m > 0.0) {
    const double rho = target_radius(spacing, followers);
    const double leader_gap = body_radius_m + leader_body_radius_m + margin;
    if (rho < leader_gap - kTolerance) {
      errors.push_back(
          {"spacing",
           format("spacing L = {} m with {} followers gives a target radius rho = {} m "
                  "(paper eq. 13), which leaves no room for the leader's body: follower "
                  "(radius {} m) and leader (radius {} m) bodies plus body_margin {} m need "
                  "rho >= {} m; increase the spacing",
                  spacing, followers, rho, body_radius_m, leader_body_radius_m, margin,
                  leader_gap)});
    }
  }
}

}  // namespace fleetform::formation
