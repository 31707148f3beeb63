#pragma once
// Kinematic tracking laws (docs/design.md §3.1): from a reference and the robot's (estimated)
// state they produce the commanded body velocity v_c = (v_c, w_c) and its time derivative,
// computed analytically so that no noisy difference reaches the dynamic controllers.
#include <string>

#include "fleetform/common/config_error.hpp"
#include "fleetform/common/named_enum.hpp"
#include "fleetform/common/types.hpp"
#include "fleetform/model/plant.hpp"
#include "fleetform/reference/reference.hpp"

namespace fleetform::control {

using reference::Reference;

struct KinematicCommand {
  Vec2 velocity = Vec2::Zero();      // (v_c, w_c) in m/s, rad/s
  Vec2 acceleration = Vec2::Zero();  // (v_c', w_c') in m/s^2, rad/s^2
};

/// The kinematic tracking laws (scenario key `control.kinematic.type`).
enum class KinematicLawType { lookahead, backstepping };
}  // namespace fleetform::control

template <>
struct fleetform::EnumNames<fleetform::control::KinematicLawType> {
  static constexpr std::array values = {
      std::pair{control::KinematicLawType::lookahead, std::string_view("lookahead")},
      std::pair{control::KinematicLawType::backstepping, std::string_view("backstepping")}};
};

namespace fleetform::control {

struct KinematicLawConfig {
  KinematicLawType type = KinematicLawType::lookahead;
  double kp = 1.0;  // 1/s, lookahead gain K_p (isotropic)
  double k1 = 1.0;  // 1/s, backstepping along-track gain
  double k2 = 2.0;  // 1/m^2, backstepping cross-track gain
  double k3 = 2.0;  // 1/m, backstepping heading gain
  /// Appends one error per invalid field (key = YAML key); never throws.
  void validate(ConfigErrors& errors) const;
};

/// `lookahead`: u = p_d' + K_p (p_d - P), v_c = J(theta)^-1 u (docs/design.md §3.1); its derivative
/// uses P' = J v and theta' = w of the measured state. lookahead_m = d (m).
/// @pre lookahead_m > 0 (J^-1 divides by it). Never throws; no allocation.
KinematicCommand lookahead_law(const KinematicLawConfig& config, double lookahead_m,
                               const model::RobotState& state, const Reference& reference);

/// `backstepping` (Kanayama 1990 / Fierro & Lewis 1997): the reference axle pose is derived from
/// the reference point's motion (heading of p_d', speed |p_d'|, curvature), e = T_e (q_r - q),
/// v_c = v_r cos e3 + k1 e1, w_c = w_r + k2 v_r e2 + k3 v_r sin e3.
/// The axle centre, not P, tracks p_d. Below a reference speed of 1e-6 m/s the reference heading is
/// the robot's own. Never throws; no allocation.
KinematicCommand backstepping_law(const KinematicLawConfig& config, const model::RobotState& state,
                                  const Reference& reference);

/// Dispatches on config.type. @pre as the chosen law. Never throws; no allocation.
KinematicCommand kinematic_command(const KinematicLawConfig& config, double lookahead_m,
                                   const model::RobotState& state, const Reference& reference);

}  // namespace fleetform::control
