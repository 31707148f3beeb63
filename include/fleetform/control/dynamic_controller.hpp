#pragma once
// Dynamic (inner-loop) controllers: from the kinematic command and the measured body velocities
// they produce wheel torques (DESIGN.md section 3). The dynamics (m, I, b, friction, disturbance)
// are unknown to all of them except `computed_torque`, which is given a nominal model.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "fleetform/common/config_error.hpp"
#include "fleetform/common/types.hpp"
#include "fleetform/control/kinematic_law.hpp"
#include "fleetform/control/neural_net.hpp"
#include "fleetform/model/plant.hpp"

namespace fleetform::control {

struct DynamicControllerConfig {
  std::string type =
      "nn_velocity";     // kinematic | pd | computed_torque | nn_velocity | nn_point | open_loop
  Vec2 k4{100.0, 50.0};  // velocity-error gains of pd / nn_velocity (N s/m, N m s/rad)
  Vec2 k4_computed_torque{10.0, 10.0};  // 1/s, computed_torque's K4'
  double lambda = 2.0;                  // 1/s, nn_point filtered-error gain (r_f = e' + Lambda e)
  double kv = 50.0;                     // N s/m, nn_point gain on r_f
  Vec2 open_loop_torques{0.0, 0.0};     // N m (tau_R, tau_L) for open_loop (YAML key "torques")
  NeuralNetConfig network;              // shared by nn_velocity and nn_point
  /// Error keys: type, k4, k4_computed_torque, lambda, kv, torques, network.<key>.
  void validate(ConfigErrors& errors) const;
};

/// Everything a dynamic controller may use at one control tick.
struct ControlInput {
  double t_s = 0.0;
  double dt_s = 0.01;        // control period (for the Euler update of the NN weights)
  model::RobotState state;   // the robot's own estimate (pose) and encoder velocities
  KinematicCommand command;  // v_c and v_c'
  Reference reference;       // p_d and derivatives (nn_point works on P directly)
};

struct ControlOutput {
  Vec2 wheel_torques = Vec2::Zero();  // (tau_R, tau_L) before saturation
  /// `kinematic` only: the velocity the ideal robot is given instantly (v = v_c).
  bool sets_velocity = false;
  Vec2 velocity = Vec2::Zero();
};

/// Model knowledge handed to controllers: kinematics always; the nominal dynamics are used by
/// `computed_torque` only.
struct ControllerModel {
  double wheel_radius = 0.05;
  double half_track = 0.5;
  double lookahead = 0.8;
  model::RobotParams nominal;  // computed_torque's belief of the dynamics
};

class DynamicController {
 public:
  virtual ~DynamicController() = default;
  /// One control tick; may update internal state (NN weights). Must not allocate.
  virtual ControlOutput compute(const ControlInput& input) = 0;
  /// Frobenius norms of the NN weights (W, V); zeros for controllers without a network.
  virtual std::array<double, 2> weight_norms() const { return {0.0, 0.0}; }
};

using ControllerFactory = std::function<std::unique_ptr<DynamicController>(
    const DynamicControllerConfig&, const ControllerModel&, std::uint64_t seed)>;

/// The one registry of dynamic controllers: adding one is a file pair plus one line here.
const std::vector<std::pair<std::string, ControllerFactory>>& controller_registry();

/// Names of all registered controllers, in registry order.
std::vector<std::string> controller_names();

/// Builds the controller named config.type; throws std::invalid_argument for an unknown name or
/// for a configuration that fails validate() (the message names the first offending key).
std::unique_ptr<DynamicController> make_controller(const DynamicControllerConfig& config,
                                                   const ControllerModel& model,
                                                   std::uint64_t seed);

}  // namespace fleetform::control
