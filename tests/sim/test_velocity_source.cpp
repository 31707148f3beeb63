// Robots driven by velocity commands (`control.source: ros2`, Simulation::set_velocity_command):
// the dynamic controller tracks the command, and a command older than the timeout means stop.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "fleetform/fleetform.hpp"

namespace fs = fleetform::scenario;
namespace fsim = fleetform::sim;
using fleetform::Vec2;

namespace {

fs::Scenario rover(double timeout_s) {
  return fs::parse_scenario(
      "duration: 20\n"
      "robots:\n"
      "  - {name: rover, start: [1, 2, 0.5], control: {source: ros2, command_timeout: " +
          std::to_string(timeout_s) +
          "}}\n"
          "  - {name: walker, start: [5, 5, 0], path: {type: hold}}\n",
      "rover.yaml");
}

}  // namespace

TEST(VelocitySource, WithoutCommandsTheRobotStaysWhereItIs) {
  fsim::Simulation sim(rover(0.5), {.threads = 1});
  sim.advance_to(3.0);
  const fsim::RobotView& r = sim.robots()[0];
  EXPECT_NEAR(r.state.x, 1.0, 1e-6);
  EXPECT_NEAR(r.state.y, 2.0, 1e-6);
  EXPECT_NEAR(r.state.v, 0.0, 1e-6);
}

TEST(VelocitySource, TheControllerTracksAHeldCommand) {
  fsim::Simulation sim(rover(1000.0), {.threads = 1});
  const fsim::RobotId id = *sim.find_robot("rover");
  sim.set_velocity_command(id, Vec2(0.4, 0.2), 0.0);
  sim.advance_to(15.0);
  const fsim::RobotView& r = sim.robot(id);
  EXPECT_NEAR(r.state.v, 0.4, 0.02);
  EXPECT_NEAR(r.state.omega, 0.2, 0.02);
  // A constant (v, omega) drives a circle of radius v / omega = 2 m: the robot stays on it.
  // Its centre is 2 m to the left of the start heading 0.5 rad.
  const Vec2 centre(1.0 - 2.0 * std::sin(0.5), 2.0 + 2.0 * std::cos(0.5));
  EXPECT_NEAR((Vec2(r.state.x, r.state.y) - centre).norm(), 2.0, 0.1);
}

TEST(VelocitySource, AStaleCommandMeansStop) {
  fsim::Simulation sim(rover(0.5), {.threads = 1});
  const fsim::RobotId id = *sim.find_robot("rover");
  sim.set_velocity_command(id, Vec2(0.5, 0.0), 0.0);
  sim.advance_to(0.5);
  const double moving = sim.robot(id).state.v;
  EXPECT_GT(moving, 0.05);  // it started after the command
  sim.advance_to(6.0);      // the command timed out at 0.5 s
  const fsim::RobotView& r = sim.robot(id);
  EXPECT_NEAR(r.state.v, 0.0, 0.01);
  const double x = r.state.x;
  sim.advance_to(8.0);
  EXPECT_NEAR(sim.robot(id).state.x, x, 0.01);  // and it stays stopped
  // A fresh command moves it again.
  sim.set_velocity_command(id, Vec2(0.3, 0.0), sim.time_s());
  sim.advance_to(8.4);
  EXPECT_GT(sim.robot(id).state.v, 0.02);
}

TEST(VelocitySource, OnlyForRobotsThatTakeCommands) {
  fsim::Simulation sim(rover(0.5), {.threads = 1});
  EXPECT_THROW(sim.set_velocity_command(*sim.find_robot("walker"), Vec2(0.1, 0.0), 0.0),
               std::invalid_argument);
  EXPECT_THROW(sim.set_velocity_command(fsim::RobotId(), Vec2(0.1, 0.0), 0.0),
               std::invalid_argument);
  EXPECT_THROW(sim.set_velocity_command(fsim::RobotId(7), Vec2(0.1, 0.0), 0.0),
               std::invalid_argument);
  EXPECT_THROW(sim.set_velocity_command(*sim.find_robot("rover"), Vec2(NAN, 0.0), 0.0),
               std::invalid_argument);
}
