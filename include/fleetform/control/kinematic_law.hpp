#pragma once
// Kinematic tracking laws (docs/design.md §3.1): from a reference and the robot's (estimated)
// state they produce the commanded body velocity v_c = (v_c, w_c) and its time derivative,
// computed analytically so that no noisy difference reaches the dynamic controllers.
#include <string>

#include "fleetform/common/config_error.hpp"
#include "fleetform/common/types.hpp"
#include "fleetform/model/plant.hpp"
#include "fleetform/reference/reference.hpp"

namespace fleetform::control {

using reference::Reference;

struct KinematicCommand {
  Vec2 velocity = Vec2::Zero();      // (v_c, w_c)
  Vec2 acceleration = Vec2::Zero();  // (v_c', w_c')
};

struct KinematicLawConfig {
  std::string type = "lookahead";  // lookahead | backstepping
  double kp = 1.0;                 // 1/s, lookahead gain K_p (isotropic)
  double k1 = 1.0;                 // 1/s, backstepping along-track gain
  double k2 = 2.0;                 // 1/m^2, backstepping cross-track gain
  double k3 = 2.0;                 // 1/m, backstepping heading gain
  void validate(ConfigErrors& errors) const;
};

/// `lookahead`: u = p_d' + K_p (p_d - P), v_c = J(theta)^-1 u (docs/design.md §3.1); its derivative
/// uses P' = J v and theta' = w of the measured state.
KinematicCommand lookahead_law(const KinematicLawConfig& config, double lookahead_m,
                               const model::RobotState& state, const Reference& reference);

/// `backstepping` (Kanayama 1990 / Fierro & Lewis 1997): the reference axle pose is derived from
/// the reference point's motion (heading of p_d', speed |p_d'|, curvature), e = T_e (q_r - q),
/// v_c = v_r cos e3 + k1 e1, w_c = w_r + k2 v_r e2 + k3 v_r sin e3.
KinematicCommand backstepping_law(const KinematicLawConfig& config, const model::RobotState& state,
                                  const Reference& reference);

/// Dispatches on config.type.
KinematicCommand kinematic_command(const KinematicLawConfig& config, double lookahead_m,
                                   const model::RobotState& state, const Reference& reference);

}  // namespace fleetform::control
