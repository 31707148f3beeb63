// Dynamic controllers (docs/design.md §3.2) on hand-computed cases, the registry and validation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "fleetform/control/dynamic_controller.hpp"

namespace fleetform::control {
namespace {

// B_bar^-1 = (r/2) [[1, 1/R], [1, -1/R]] with r = 0.05, R = 0.5: tau_R = 0.025 (F + 2 T),
// tau_L = 0.025 (F - 2 T).
Vec2 wheel_torques_for(double force, double torque) {
  return Vec2(0.025 * (force + 2.0 * torque), 0.025 * (force - 2.0 * torque));
}

ControlInput velocity_case() {
  ControlInput in;
  in.t_s = 1.0;
  in.dt_s = 0.01;
  in.state = model::RobotState{0.3, -0.4, 0.6, 0.2, 0.1};
  in.command.velocity = Vec2(0.5, 0.3);  // e_c = (0.3, 0.2)
  in.command.acceleration = Vec2(0.1, -0.2);
  return in;
}

/// The controller `type` with its defaults, changed by `overrides` (a JSON merge patch).
std::unique_ptr<DynamicController> make(const std::string& type,
                                        const ControllerParams& overrides = ControllerParams(),
                                        ControllerModel model = {}) {
  DynamicControllerConfig config = dynamic_controller_config(type);
  if (overrides.is_object()) config.params.merge_patch(overrides);
  return make_controller(config, model, 5);
}

TEST(Registry, HasTheSixControllersInOrder) {
  const std::vector<std::string> expected = {"kinematic",   "pd",       "computed_torque",
                                             "nn_velocity", "nn_point", "open_loop"};
  const std::vector<std::string> names = controller_names();
  ASSERT_GE(names.size(), expected.size());
  EXPECT_EQ(std::vector<std::string>(names.begin(), names.begin() + 6), expected);
  for (const std::string& name : expected) EXPECT_NE(make(name), nullptr) << name;
}

TEST(Registry, UnknownNameThrowsListingValidNames) {
  try {
    make("lqr");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("lqr"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("nn_point"), std::string::npos);
  }
}

TEST(Registry, InvalidConfigurationThrows) {
  EXPECT_THROW(make("pd", {{"k4", {-1.0, 50.0}}}), std::invalid_argument);
  EXPECT_THROW(make("pd", {{"k4", {1.0, 50.0, 3.0}}}), std::invalid_argument);  // wrong length
  EXPECT_THROW(make("pd", {{"kv", 1.0}}), std::invalid_argument);  // a key pd does not have
}

TEST(KinematicController, SetsVelocityToTheCommand) {
  const auto controller = make("kinematic");
  EXPECT_TRUE(controller->sets_velocity());
  EXPECT_FALSE(controller->weight_norms().has_value());
  const ControlOutput out = controller->compute(velocity_case());
  EXPECT_EQ(out.velocity, Vec2(0.5, 0.3));
  EXPECT_EQ(out.wheel_torques, Vec2::Zero());
}

TEST(OpenLoopController, AppliesConfiguredTorques) {
  const auto controller = make("open_loop", {{"torques", {1.5, -0.5}}});
  EXPECT_FALSE(controller->sets_velocity());
  const ControlOutput out = controller->compute(velocity_case());
  EXPECT_EQ(out.wheel_torques, Vec2(1.5, -0.5));
}

TEST(PdController, HandComputedCase) {
  // K4 e_c = (100 * 0.3, 50 * 0.2) = (30, 10): tau = (1.25, 0.25).
  const ControlOutput out = make("pd")->compute(velocity_case());
  EXPECT_NEAR(out.wheel_torques.x(), 1.25, 1e-12);
  EXPECT_NEAR(out.wheel_torques.y(), 0.25, 1e-12);
}

model::RobotParams known_model() {
  model::RobotParams p;
  p.com_offset = 0.1;
  p.friction = {2.0, 1.0, 0.01};
  return p;
}

TEST(ComputedTorqueController, HandComputedCase) {
  // M_bar = diag(10, 5 + 10 * 0.1^2) = diag(10, 5.1); v_c' + K4' e_c = (0.1 + 3, -0.2 + 2);
  // V_bar v = m b (-w^2, v w) = (-0.01, 0.02); F = (2 v + tanh(v / 0.01), 2 w + tanh(w / 0.01)).
  ControllerModel model;
  model.nominal = known_model();
  const ControlOutput out = make("computed_torque", {}, model)->compute(velocity_case());
  const double force = 10.0 * 3.1 - 0.01 + 0.4 + std::tanh(20.0);
  const double torque = 5.1 * 1.8 + 0.02 + 0.2 + std::tanh(10.0);
  const Vec2 expected = wheel_torques_for(force, torque);
  EXPECT_NEAR(out.wheel_torques.x(), expected.x(), 1e-12);
  EXPECT_NEAR(out.wheel_torques.y(), expected.y(), 1e-12);
}

TEST(ComputedTorqueController, LinearisesTheExactPlant) {
  // With the true model and no disturbance, the plant's acceleration under the computed torque is
  // exactly v_c' + K4' e_c (feedback linearisation).
  ControllerModel model;
  model.nominal = known_model();
  const ControlInput in = velocity_case();
  const ControlOutput out = make("computed_torque", {}, model)->compute(in);
  const model::StateDerivative d =
      model::plant_derivative(model.nominal, {}, in.state, out.wheel_torques, in.t_s);
  EXPECT_NEAR(d.v, 0.1 + 10.0 * 0.3, 1e-12);
  EXPECT_NEAR(d.omega, -0.2 + 10.0 * 0.2, 1e-12);
}

TEST(NnVelocityController, ZeroOutputWeightsGivePdPartThenLearns) {
  auto nn = make("nn_velocity");
  auto pd = make("pd");
  const ControlInput in = velocity_case();
  ASSERT_TRUE(nn->weight_norms().has_value());
  EXPECT_FALSE(pd->weight_norms().has_value());
  EXPECT_EQ(nn->weight_norms()->w, 0.0);
  EXPECT_GT(nn->weight_norms()->v, 0.0);  // V_0 seeded
  const ControlOutput first = nn->compute(in);
  EXPECT_NEAR((first.wheel_torques - pd->compute(in).wheel_torques).norm(), 0.0, 1e-12);
  // The error e_c = (0.3, 0.2) was positive on both channels: the learnt f_hat now pushes in the
  // same direction, so the next torque is larger than the PD part on both body channels.
  EXPECT_GT(nn->weight_norms()->w, 0.0);
  const ControlOutput second = nn->compute(in);
  const Mat2 b = model::input_matrix(0.05, 0.5);
  const Vec2 body_first = b * first.wheel_torques, body_second = b * second.wheel_torques;
  EXPECT_GT(body_second.x(), body_first.x());
  EXPECT_GT(body_second.y(), body_first.y());
}

TEST(NnVelocityController, RobustTermAddsToThePdPart) {
  // With V_0 = 0 and W_0 = 0, ||Z|| = 0 and -gamma = K_Z Z_B e_c: like pd with K4 + K_Z Z_B.
  const ControllerParams network = {{"kz", 0.5}, {"zb", 20.0}, {"initial_v_range", 0.0}};
  const ControlOutput out = make("nn_velocity", {{"network", network}})->compute(velocity_case());
  const Vec2 expected = wheel_torques_for((100.0 + 10.0) * 0.3, (50.0 + 10.0) * 0.2);
  EXPECT_NEAR((out.wheel_torques - expected).norm(), 0.0, 1e-12);
}

TEST(NnPointController, TorqueMappingIsBInverseJTranspose) {
  // theta = 0, d = 0.8, at rest at the origin: P = (0.8, 0). p_d = (1, 0.1), p_d' = (0.2, 0.1):
  // e = (0.2, 0.1), e' = (0.2, 0.1), r_f = e' + 2 e = (0.6, 0.3), u_P = K_v r_f = (30, 15)
  // (W_0 = 0), J^T u_P = (30, 0.8 * 15) = (30, 12): tau = (1.35, 0.15).
  ControlInput in;
  in.reference.point = Vec2(1.0, 0.1);
  in.reference.point_velocity = Vec2(0.2, 0.1);
  const ControlOutput out = make("nn_point")->compute(in);
  EXPECT_NEAR(out.wheel_torques.x(), 1.35, 1e-12);
  EXPECT_NEAR(out.wheel_torques.y(), 0.15, 1e-12);
}

TEST(NnPointController, TorqueMappingAtAGeneralHeading) {
  // theta = 2: the body force/torque is J(theta)^T u_P, i.e. u_P's along-heading component and
  // d times its component across the heading.
  ControlInput in;
  in.state = model::RobotState{0.5, 0.5, 2.0, 0.3, -0.1};
  in.reference.point = Vec2(0.0, 1.5);
  in.reference.point_velocity = Vec2(-0.3, 0.2);
  in.reference.point_acceleration = Vec2(0.05, 0.0);  // enters the NN input only
  const ControlOutput out = make("nn_point")->compute(in);
  const Mat2 j = model::point_jacobian(2.0, 0.8);
  const Vec2 e = in.reference.point - model::control_point(in.state, 0.8);
  const Vec2 e_dot = in.reference.point_velocity - j * Vec2(0.3, -0.1);
  const Vec2 u_p = 50.0 * (e_dot + 2.0 * e);
  const Vec2 body(std::cos(2.0) * u_p.x() + std::sin(2.0) * u_p.y(),
                  0.8 * (-std::sin(2.0) * u_p.x() + std::cos(2.0) * u_p.y()));
  const Vec2 expected = wheel_torques_for(body.x(), body.y());
  EXPECT_NEAR((out.wheel_torques - expected).norm(), 0.0, 1e-12);
}

TEST(DynamicControllerConfig, DefaultsAreValidForEveryBuiltIn) {
  for (const std::string& name : controller_names()) {
    ConfigErrors errors;
    dynamic_controller_config(name).validate(errors);
    EXPECT_TRUE(errors.empty()) << name << ": " << (errors.empty() ? "" : errors[0].message);
  }
  ConfigErrors errors;
  DynamicControllerConfig{}.validate(errors);  // nn_velocity with its defaults
  EXPECT_TRUE(errors.empty());
}

TEST(DynamicControllerConfig, EachControllerValidatesOnlyItsOwnKeys) {
  auto keys_of = [](const std::string& type, const ControllerParams& patch) {
    DynamicControllerConfig config = dynamic_controller_config(type);
    config.params.merge_patch(patch);
    ConfigErrors errors;
    config.validate(errors);
    std::vector<std::string> keys;
    for (const ConfigError& e : errors) keys.push_back(e.key);
    return keys;
  };
  using Keys = std::vector<std::string>;
  EXPECT_EQ(keys_of("pd", {{"k4", {100.0, 0.0}}}), Keys{"k4"});
  EXPECT_EQ(keys_of("computed_torque", {{"k4", {std::nan(""), 10.0}}}), Keys{"k4"});
  EXPECT_EQ(keys_of("nn_point", {{"lambda", -2.0}, {"kv", 0.0}}), (Keys{"lambda", "kv"}));
  EXPECT_EQ(keys_of("open_loop", {{"torques", {INFINITY, 0.0}}}), Keys{"torques"});
  EXPECT_EQ(keys_of("nn_velocity", {{"network", {{"hidden", 0}, {"f_gain", 1e5}}}}),
            (Keys{"network.hidden", "network.f_gain"}));
  EXPECT_EQ(keys_of("nn_velocity", {{"network", {{"hidden", 2.5}}}}), Keys{"network"});
  // Keys of another controller, and values of the wrong kind, are errors of their own.
  EXPECT_EQ(keys_of("pd", {{"lambda", 2.0}}), Keys{"lambda"});
  EXPECT_EQ(keys_of("pd", {{"k4", "fast"}}), Keys{"k4"});
  EXPECT_EQ(keys_of("nn_point", {{"network", {{"hiden", 3}}}}), Keys{"network.hiden"});

  DynamicControllerConfig unknown;
  unknown.type = "lqr";
  ConfigErrors errors;
  unknown.validate(errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].key, "type");
  for (const std::string& name : controller_names()) {
    EXPECT_NE(errors[0].message.find(name), std::string::npos) << name;
  }
}

TEST(DynamicControllerConfig, MissingKeysAreReported) {
  DynamicControllerConfig config = dynamic_controller_config("nn_point");
  config.params.erase("kv");
  ConfigErrors errors;
  config.validate(errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].key, "kv");
}

// A user controller: a bang-bang law with its own key, registered once for the whole test binary.
class BangBang final : public DynamicController {
 public:
  explicit BangBang(double torque) : torque_(torque) {}
  ControlOutput compute(const ControlInput& in) override {
    ControlOutput out;
    const double e = in.command.velocity.x() - in.state.v;
    out.wheel_torques = Vec2::Constant(e > 0 ? torque_ : -torque_);
    return out;
  }

 private:
  double torque_;
};

void register_bang_bang_once() {
  static const bool done = [] {
    register_controller(
        "test_bang_bang",
        [](const ControllerParams& p, const ControllerModel&, std::uint64_t) {
          return std::make_unique<BangBang>(number_param(p, "torque"));
        },
        {{"torque", 2.0}},
        [](const ControllerParams& p, ConfigErrors& errors) {
          require(errors, number_param(p, "torque") > 0.0, "torque", "must be > 0 N m");
        });
    return true;
  }();
  (void)done;
}

TEST(Registry, UserControllerIsBuiltByNameWithItsOwnKeys) {
  register_bang_bang_once();
  const std::vector<std::string> names = controller_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "test_bang_bang"), names.end());
  const ControlOutput out = make("test_bang_bang", {{"torque", 3.0}})->compute(velocity_case());
  EXPECT_EQ(out.wheel_torques, Vec2(3.0, 3.0));  // v_c = 0.5 > v = 0.2
  EXPECT_THROW(make("test_bang_bang", {{"torque", -1.0}}), std::invalid_argument);
  EXPECT_THROW(make("test_bang_bang", {{"k4", {1.0, 1.0}}}), std::invalid_argument);
}

TEST(Registry, RegistrationPreconditionsAreChecked) {
  register_bang_bang_once();
  auto factory = [](const ControllerParams&, const ControllerModel&, std::uint64_t) {
    return std::unique_ptr<DynamicController>(std::make_unique<BangBang>(1.0));
  };
  EXPECT_THROW(register_controller("test_bang_bang", factory), std::invalid_argument);  // taken
  EXPECT_THROW(register_controller("pd", factory), std::invalid_argument);
  EXPECT_THROW(register_controller("Bad Name", factory), std::invalid_argument);
  EXPECT_THROW(register_controller("", factory), std::invalid_argument);
  EXPECT_THROW(register_controller("no_factory", ControllerFactory{}), std::invalid_argument);
  EXPECT_THROW(register_controller("list_defaults", factory, ControllerParams::array({1.0})),
               std::invalid_argument);
  EXPECT_THROW(register_controller("typed", factory, {{"type", 1.0}}), std::invalid_argument);
  EXPECT_EQ(find_controller("no_factory"), nullptr);
}

}  // namespace
}  // namespace fleetform::control
