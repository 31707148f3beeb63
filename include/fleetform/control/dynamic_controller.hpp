#pragma once
// Dynamic (inner-loop) controllers: from the kinematic command and the measured body velocities
// they produce wheel torques (docs/design.md §3). The dynamics (m, I, b, friction, disturbance)
// are unknown to all of them except `computed_torque`, which is given a nominal model.
//
// Controllers are open: each one is registered by name with its own configuration keys (their
// defaults and a validate function), and scenario files name it under `control.dynamic.type`.
// Nothing outside a controller names a controller type; what the rest of the library needs to
// know about one comes from its capabilities (sets_velocity(), weight_norms()).
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fleetform/common/config_error.hpp"
#include "fleetform/common/types.hpp"
#include "fleetform/control/controller_params.hpp"
#include "fleetform/control/kinematic_law.hpp"
#include "fleetform/model/plant.hpp"

namespace fleetform::control {

/// The default keys of the registered controller `type`; an empty map for an unknown name.
ControllerParams controller_defaults(std::string_view type);

/// Which controller a robot runs and its configuration keys.
struct DynamicControllerConfig {
  std::string type = "nn_velocity";  // a registered controller name (controller_names())
  /// The controller's keys: every key of its definition's defaults, with the values in use.
  /// Use dynamic_controller_config(type) to start from the defaults of a type.
  ControllerParams params = controller_defaults(type);

  /// Error keys: `type` (unknown controller), then the controller's own keys (e.g. `k4`,
  /// `network.hidden`): keys its defaults do not have, values of the wrong kind, and whatever the
  /// controller's validate function reports. Never throws.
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
  Vec2 wheel_torques = Vec2::Zero();  // N m, (tau_R, tau_L) before saturation
  /// Kinematic-level controllers only (see DynamicController::sets_velocity()): the body velocity
  /// (v in m/s, omega in rad/s) the ideal robot is given instantly.
  Vec2 velocity = Vec2::Zero();
};

/// Model knowledge handed to controllers: kinematics always; the nominal dynamics are meant for
/// model-based controllers (`computed_torque`) only.
struct ControllerModel {
  double wheel_radius = 0.05;  // m
  double half_track = 0.5;     // m
  double lookahead = 0.8;      // m
  model::RobotParams nominal;  // the controller's belief of the dynamics
};

/// What an `nn_velocity` controller is made of (DynamicController::nn_velocity_law()).
struct NnVelocityLaw {
  Vec2 k4 = Vec2::Zero();            // N s/m, N m s/rad: gain on e_c
  Mat2 b_inv = Mat2::Identity();     // B_bar^-1: body force and torque to wheel torques
  const TwoLayerNet* net = nullptr;  // 6 inputs [v, omega, v_c, omega_c, v_c', omega_c'], 2 outputs
};

/// Frobenius norms of a learning controller's weight matrices (W: output layer, V: hidden layer).
struct WeightNorms {
  double w = 0.0;
  double v = 0.0;
};

class DynamicController {
 public:
  virtual ~DynamicController() = default;
  /// One control tick; may update internal state (NN weights). Should not allocate: it runs on
  /// the per-tick hot path.
  virtual ControlOutput compute(const ControlInput& input) = 0;
  /// Capability: true for a kinematic-level controller, whose robot has no dynamics (v = the
  /// returned ControlOutput::velocity instantly, the idealised robot of kinematic simulators).
  virtual bool sets_velocity() const { return false; }
  /// Capability: the weight norms of a learning controller (recorded in nn.csv); nullopt for a
  /// controller without weights.
  virtual std::optional<WeightNorms> weight_norms() const { return std::nullopt; }
  /// Capability: a controller of the `nn_velocity` law (tau = B_bar^-1 (f_hat + K4 e_c - gamma))
  /// hands over its gains and network, so that NnVelocityBatch (nn_velocity_batch.hpp) can run
  /// it together with others; nullopt for every other controller. The network pointed to stays
  /// owned by the controller.
  virtual std::optional<NnVelocityLaw> nn_velocity_law() const { return std::nullopt; }
  /// Capability: true (the default) when compute() may run on any of the simulation's threads,
  /// at the same time as other robots' controllers. False for a controller that must run on the
  /// thread that steps the simulation, one robot after another in robot order (a Python callable:
  /// its calls hold the interpreter's lock anyway, and a worker thread would need an interpreter
  /// thread state of its own).
  virtual bool thread_safe() const { return true; }
};

/// Builds one controller for one robot. `params` has passed the definition's checks; `seed` is
/// the robot's own seed (derived from the scenario seed and the robot index).
using ControllerFactory = std::function<std::unique_ptr<DynamicController>(
    const ControllerParams& params, const ControllerModel& model, std::uint64_t seed)>;

/// Checks a controller's keys beyond their kind (which the registry checks against the
/// defaults): appends {key, message} for each problem, e.g. {"k4", "must be > 0"}.
using ControllerValidator = std::function<void(const ControllerParams& params, ConfigErrors&)>;

/// Everything the registry knows about one controller.
struct ControllerDefinition {
  std::string name;         // the name scenario files use: [a-z0-9_]+ (e.g. "my_lqr")
  std::string description;  // one line, for `fleetform` listings and docs
  /// Every configuration key with its default value, in the order they are written to the
  /// resolved scenario. Numbers, true/false, text, lists of numbers, and nested maps.
  ControllerParams defaults = ControllerParams::object();
  ControllerValidator validate;  // optional
  ControllerFactory factory;     // required
};

/// Adds a user controller to the registry; scenario files can then name it.
/// @pre definition.name is non-empty, made of [a-z0-9_], and not yet registered;
///      definition.factory is set; definition.defaults is a map (JSON object).
/// @throws std::invalid_argument when a precondition does not hold.
/// Thread-safe; registration normally happens once at program start.
void register_controller(ControllerDefinition definition);
/// Shorthand for a controller with its factory, keys and validator.
void register_controller(std::string name, ControllerFactory factory,
                         ControllerParams defaults = ControllerParams::object(),
                         ControllerValidator validate = {});

/// The registered controller named `name`, or nullptr.
const ControllerDefinition* find_controller(std::string_view name);

/// Names of all registered controllers: the built-ins first, then user ones in registration order.
std::vector<std::string> controller_names();

/// The configuration of controller `type` with all its default keys.
/// @throws std::invalid_argument if no controller of that name is registered.
DynamicControllerConfig dynamic_controller_config(const std::string& type);

/// Builds the controller named config.type.
/// @throws std::invalid_argument for an unknown name or for a configuration that fails
///         validate() (the message names the first offending key).
std::unique_ptr<DynamicController> make_controller(const DynamicControllerConfig& config,
                                                   const ControllerModel& model,
                                                   std::uint64_t seed);

}  // namespace fleetform::control
