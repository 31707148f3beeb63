// Real robots (`hardware: ros2`) through the library: Simulation::set_measured_state takes a
// robot's measured state, Simulation::hardware_command gives the (v, omega) to send it, and a
// robot whose measurements stop is lost (a fault) while the formation re-forms without it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "fleetform/fleetform.hpp"

namespace fs = fleetform::scenario;
namespace fsim = fleetform::sim;
using fleetform::Vec2;

namespace {

/// A virtual leader holding the origin and four followers around it, every robot a kinematic
/// (ideal) one; with `real` the followers are real robots instead. With `far`, follower2 starts
/// far out (so that, stopped on its way in, it stays clear of the others' polygon).
fs::Scenario square(bool real, double duration_s = 20.0, bool far = false) {
  const std::string hw = real ? ", hardware: ros2, hardware_timeout: 0.5" : "";
  const std::string second = far ? "5.0, 3.5, -2.5" : "1.8, 0.9, 1.2";
  return fs::parse_scenario("duration: " + std::to_string(duration_s) +
                                "\n"
                                "control: {dynamic: {type: kinematic}}\n"
                                "leader: {type: virtual, start: [0, 0, 0]}\n"
                                "formation: {spacing: 2.0, sensing_range: 4.0}\n"
                                "followers:\n"
                                "  - {start: [1.0, -1.6, 0.3]" +
                                hw + "}\n  - {start: [" + second + "]" + hw +
                                "}\n  - {start: [-1.2, 1.4, 2.5]" + hw +
                                "}\n  - {start: [-1.5, -1.2, -1.9]" + hw + "}\n",
                            "square.yaml");
}

/// The exact arc of a unicycle over the physics sub-steps, as the plant integrates an ideal
/// robot: the played "real" robot of these tests.
fleetform::model::RobotState drive(fleetform::model::RobotState s, const Vec2& command,
                                   const fs::Scenario& sc) {
  s.v = command.x();
  s.omega = command.y();
  const double h = sc.dt.physics;
  const long long steps = std::llround(sc.dt.control / h);
  for (long long k = 0; k < steps; ++k) {
    const double dtheta = s.omega * h;
    const double mid = s.theta + 0.5 * dtheta;
    const double chord = std::abs(dtheta) > 1e-12 ? 2.0 * std::sin(0.5 * dtheta) / dtheta : 1.0;
    s.x += s.v * h * chord * std::cos(mid);
    s.y += s.v * h * chord * std::sin(mid);
    s.theta += dtheta;
  }
  return s;
}

/// Steps `sim` to t_end_s, playing every real robot but those in `silent` after silent_from_s.
void play(fsim::Simulation& sim, double t_end_s, const std::vector<std::string>& silent = {},
          double silent_from_s = 0.0) {
  const fs::Scenario& sc = sim.scenario();
  std::vector<fsim::RobotId> ids;
  for (const fsim::RobotView& r : sim.robots()) {
    if (r.hardware) ids.push_back(*sim.find_robot(r.name));
  }
  auto measure = [&](double stamp_s) {
    for (fsim::RobotId id : ids) {
      const bool quiet =
          std::find(silent.begin(), silent.end(), sim.robot(id).name) != silent.end();
      if (quiet && stamp_s > silent_from_s) continue;
      sim.set_measured_state(id, sim.robot(id).state, stamp_s);
    }
  };
  if (sim.tick() == 0) measure(0.0);  // each robot reports where it starts
  while (sim.status() == fsim::Status::running && sim.time_s() < t_end_s - 1e-9) {
    const double next_s = sim.time_s() + sc.dt.control;
    for (fsim::RobotId id : ids) {
      const fsim::RobotView& r = sim.robot(id);
      if (r.halted) continue;
      const bool quiet =
          std::find(silent.begin(), silent.end(), r.name) != silent.end() && next_s > silent_from_s;
      if (!quiet) sim.set_measured_state(id, drive(r.state, sim.hardware_command(id), sc), next_s);
    }
    sim.step();
  }
}

}  // namespace

TEST(Hardware, RealRobotsFedByExactUnicyclesMoveAsSimulatedIdealRobots) {
  // The same scenario with simulated kinematic followers: a real robot whose base does exactly
  // what it is told must follow the same trajectory, tick by tick.
  fsim::Simulation simulated(square(false), {.threads = 1});
  fsim::Simulation real(square(true), {.threads = 1});
  simulated.advance_to(12.0);
  play(real, 12.0);
  ASSERT_EQ(real.time_s(), simulated.time_s());
  for (std::size_t i = 1; i < real.robots().size(); ++i) {
    const fsim::RobotView& a = simulated.robots()[i];
    const fsim::RobotView& b = real.robots()[i];
    EXPECT_TRUE(b.hardware);
    EXPECT_FALSE(b.waiting);
    EXPECT_EQ(b.controller, "hardware");
    EXPECT_NEAR(b.state.x, a.state.x, 1e-9) << b.name;
    EXPECT_NEAR(b.state.y, a.state.y, 1e-9) << b.name;
    EXPECT_NEAR(b.state.theta, a.state.theta, 1e-9) << b.name;
    EXPECT_NEAR(b.state.v, a.state.v, 1e-9) << b.name;
  }
  // ... and they form the square: rho = L / (2 sin(pi / 4)) from the leader, 90 degrees apart.
  const double rho = 2.0 / (2.0 * std::sin(fleetform::kPi / 4.0));
  for (std::size_t i = 1; i < real.robots().size(); ++i) {
    EXPECT_NEAR(real.robots()[i].control_point.norm(), rho, 0.05 * rho);
  }
}

TEST(Hardware, AWaitingRobotIsSentNothingAndIsLostAfterItsTimeout) {
  fsim::Simulation sim(square(true), {.threads = 1});
  const fsim::RobotId id = *sim.find_robot("follower1");
  EXPECT_TRUE(sim.robot(id).waiting);
  EXPECT_EQ(sim.hardware_command(id), Vec2::Zero());
  sim.advance_to(0.5);  // the timeout is 0.5 s: not yet
  EXPECT_FALSE(sim.robot(id).halted);
  EXPECT_TRUE(sim.fault_events().empty());
  sim.step();                                // t = 0.51 s: no measurement for longer than 0.5 s
  ASSERT_EQ(sim.fault_events().size(), 4u);  // every follower: none reported
  EXPECT_EQ(sim.fault_events()[0].kind, fs::FaultKind::lost);
  EXPECT_DOUBLE_EQ(sim.fault_events()[0].t_s, 0.51);
  EXPECT_TRUE(sim.robot(id).halted);
  EXPECT_FALSE(sim.robot(id).waiting);
  // A lost robot stays lost: later measurements are ignored, it is sent (0, 0).
  sim.set_measured_state(id, {5.0, 5.0, 0.0, 0.0, 0.0}, sim.time_s());
  EXPECT_NEAR(sim.robot(id).state.x, 1.0, 1e-12);
  EXPECT_EQ(sim.hardware_command(id), Vec2::Zero());
}

TEST(Hardware, ARobotWhoseOdometryStopsIsLostAndTheOthersReform) {
  constexpr double kEnd_s = 14.0;
  fsim::Simulation sim(square(true, kEnd_s, /*far=*/true), {.threads = 1});
  // follower2 falls silent at t = 1.5 s on its way in: lost at the first tick more than 0.5 s
  // after its last measurement.
  std::vector<fsim::FaultEvent> events;
  while (sim.time_s() < kEnd_s - 1e-9 && sim.status() == fsim::Status::running) {
    play(sim, sim.time_s() + 0.01, {"follower2"}, 1.5);
    for (const fsim::FaultEvent& e : sim.fault_events()) events.push_back(e);
    if (sim.time_s() < 2.0) {
      EXPECT_FALSE(sim.robots()[2].halted) << sim.time_s();
    }
  }
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, fs::FaultKind::lost);
  EXPECT_EQ(sim.robots()[static_cast<std::size_t>(events[0].robot)].name, "follower2");
  EXPECT_NEAR(events[0].t_s, 2.01, 1e-9);
  EXPECT_TRUE(sim.robots()[2].halted);
  EXPECT_EQ(sim.hardware_command(*sim.find_robot("follower2")), Vec2::Zero());
  // The three others hold the triangle around the leader, rho = L / (2 sin(pi / 3)), 120 degrees
  // apart (not the square of four).
  const double rho = 2.0 / (2.0 * std::sin(fleetform::kPi / 3.0));
  std::vector<double> angles;
  for (const fsim::RobotView& r : sim.robots()) {
    if (r.role != fsim::Role::follower || r.halted) continue;
    EXPECT_NEAR(r.control_point.norm(), rho, 0.02 * rho) << r.name;
    angles.push_back(std::atan2(r.control_point.y(), r.control_point.x()));
  }
  ASSERT_EQ(angles.size(), 3u);
  std::sort(angles.begin(), angles.end());
  for (std::size_t i = 0; i < 3; ++i) {
    const double next = i + 1 < 3 ? angles[i + 1] : angles[0] + 2.0 * fleetform::kPi;
    EXPECT_NEAR(next - angles[i], 2.0 * fleetform::kPi / 3.0, 0.05);
  }
  const fsim::Metrics m = sim.metrics();
  ASSERT_EQ(m.faults.size(), 1u);
  EXPECT_EQ(m.faults[0].kind, "lost");
  EXPECT_EQ(m.faults[0].robot, "follower2");
  EXPECT_TRUE(m.faults[0].reformation_time_s.has_value());
  EXPECT_NE(sim.metrics_json().find("\"lost\""), std::string::npos);
}

TEST(Hardware, TheApiRefusesSimulatedRobotsAndNonFiniteStates) {
  fsim::Simulation sim(square(false), {.threads = 1});
  const fsim::RobotId id = *sim.find_robot("follower1");
  EXPECT_THROW(sim.set_measured_state(id, {0, 0, 0, 0, 0}, 0.0), std::invalid_argument);
  EXPECT_THROW((void)sim.hardware_command(id), std::invalid_argument);
  EXPECT_THROW((void)sim.hardware_command(fsim::RobotId()), std::invalid_argument);
  fsim::Simulation real(square(true), {.threads = 1});
  const fsim::RobotId rid = *real.find_robot("follower1");
  EXPECT_THROW(real.set_measured_state(rid, {std::nan(""), 0, 0, 0, 0}, 0.0),
               std::invalid_argument);
  EXPECT_THROW(real.set_measured_state(rid, {0, 0, 0, 0, 0}, INFINITY), std::invalid_argument);
}

namespace {
/// A real robot 3 m from its place in a square around a virtual leader (so that the kinematic
/// law asks for more than the limits below), measured once.
fs::Scenario lone_real_robot(const std::string& limits) {
  return fs::parse_scenario(
      "duration: 5\ncontrol: {dynamic: {type: kinematic}}\n"
      "leader: {type: virtual, start: [0, 0, 0]}\nformation: {spacing: 2.0}\n"
      "followers:\n  - {start: [-3, 0.5, 2.0], hardware: ros2, hardware_timeout: 3.0" +
          limits + "}\n",
      "lone.yaml");
}

/// The unicycle's closed form for a constant (v, omega) over dt (independent of the chord form
/// the simulation uses): x += v / omega (sin(theta + omega dt) - sin theta), y -= v / omega
/// (cos(theta + omega dt) - cos theta); the straight line when omega = 0.
fleetform::model::RobotState closed_form(fleetform::model::RobotState s, const Vec2& c, double dt) {
  const double v = c.x(), w = c.y();
  if (w == 0.0) {
    s.x += v * dt * std::cos(s.theta);
    s.y += v * dt * std::sin(s.theta);
  } else {
    s.x += v / w * (std::sin(s.theta + w * dt) - std::sin(s.theta));
    s.y -= v / w * (std::cos(s.theta + w * dt) - std::cos(s.theta));
    s.theta += w * dt;
  }
  return s;
}
}  // namespace

TEST(Hardware, BetweenOdometriesTheRobotIsTheUnicycleOfTheCommandsItWasSent) {
  // One odometry at t = 0, then silence (within the timeout): at every tick the state the next
  // command is computed from is the measured pose moved along the exact arcs of the commands
  // sent since, not the stale pose.
  fsim::Simulation sim(lone_real_robot(""), {.threads = 1});
  const fsim::RobotId id = *sim.find_robot("follower1");
  fleetform::model::RobotState expected{-3.0, 0.5, 2.0, 0.0, 0.0};
  sim.set_measured_state(id, expected, 0.0);
  const double dt = sim.scenario().dt.control;
  double moved = 0.0;
  for (int k = 0; k < 150; ++k) {
    // The command computed at t (from the state the robot is predicted at), sent now; the step
    // moves the robot along it to t + dt and computes the next one.
    const Vec2 sent = sim.hardware_command(id);
    sim.step();
    expected = closed_form(expected, sent, dt);
    const fleetform::model::RobotState& s = sim.robot(id).state;
    ASSERT_NEAR(s.x, expected.x, 1e-9) << "tick " << k;
    ASSERT_NEAR(s.y, expected.y, 1e-9) << "tick " << k;
    ASSERT_NEAR(s.theta, expected.theta, 1e-9) << "tick " << k;
    EXPECT_EQ(s.v, sent.x());
    EXPECT_EQ(s.omega, sent.y());
    moved = std::hypot(s.x + 3.0, s.y - 0.5);
  }
  EXPECT_GT(moved, 0.1);                    // it drove 0.25 m: a stale pose would not have moved
  EXPECT_TRUE(sim.fault_events().empty());  // 1.5 s of silence is within the 3 s timeout
  // A new odometry replaces the prediction at once.
  sim.set_measured_state(id, {-3.0, 0.5, 2.0, 0.0, 0.0}, sim.time_s());
  EXPECT_EQ(sim.robot(id).state.x, -3.0);
}

TEST(Hardware, EveryCommandIsWithinTheLimitAlongTheSameArc) {
  fsim::Simulation free(lone_real_robot(""), {.threads = 1});
  fsim::Simulation limited(
      lone_real_robot(", hardware_max_speed: 0.1, hardware_max_turn_rate: 0.3"), {.threads = 1});
  const fsim::RobotId id = *free.find_robot("follower1");
  free.set_measured_state(id, {-3.0, 0.5, 2.0, 0.0, 0.0}, 0.0);
  limited.set_measured_state(id, {-3.0, 0.5, 2.0, 0.0, 0.0}, 0.0);
  // The commands of t = 0, from the same state: the unlimited one scaled by one factor (the
  // arc's curvature kept).
  const Vec2 want = free.hardware_command(id), got = limited.hardware_command(id);
  const double scale = std::min({1.0, 0.1 / std::abs(want.x()), 0.3 / std::abs(want.y())});
  ASSERT_LT(scale, 1.0) << want.transpose();  // the law asks for more than the limit
  EXPECT_NEAR(got.x(), scale * want.x(), 1e-12);
  EXPECT_NEAR(got.y(), scale * want.y(), 1e-12);
  for (int k = 0; k < 300; ++k) {
    limited.step();
    const Vec2 c = limited.hardware_command(id);
    ASSERT_LE(std::abs(c.x()), 0.1 + 1e-12) << k;
    ASSERT_LE(std::abs(c.y()), 0.3 + 1e-12) << k;
  }
}

TEST(Hardware, ALimitMustBePositive) {
  for (const char* bad : {", hardware_max_speed: 0", ", hardware_max_turn_rate: -1"}) {
    EXPECT_THROW(lone_real_robot(bad), fs::ScenarioError) << bad;
  }
}
