#pragma once
// The desired motion of a robot's control point P at one instant, with the derivatives the
// kinematic laws and the nn_point controller need (all analytic, never differenced).
#include "fleetform/common/types.hpp"

namespace fleetform::reference {

struct Reference {
  Vec2 point = Vec2::Zero();               // p_d (m)
  Vec2 point_velocity = Vec2::Zero();      // p_d' (m/s)
  Vec2 point_acceleration = Vec2::Zero();  // p_d'' (m/s^2)
  Vec2 point_jerk = Vec2::Zero();          // p_d''' (m/s^3), for backstepping's w_r'
};

}  // namespace fleetform::reference
