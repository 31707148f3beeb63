// The engine as a compiled Model and per-simulation data: one model shared by several
// simulations gives the bytes of independent ones; typed robot handles; advance_to far beyond the
// run; the polygon after a fault follows the one rule rho = target_radius(L, n); a successor that
// is absent is never promoted.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "fleetform/fleetform.hpp"
#include "sim_fixture.hpp"

namespace fs = fleetform::scenario;
namespace fsim = fleetform::sim;
namespace ft = fleetform::testing;

namespace {

fs::Scenario builtin(const std::string& name, double duration) {
  fs::Scenario sc = fs::parse_scenario(fs::find_builtin(name)->yaml, name);
  sc.duration = duration;
  return sc;
}

/// fault-leader-loss without its fault, `duration` s long (dt.control = 10 ms).
fs::Scenario no_faults(double duration) {
  fs::Scenario sc = builtin("fault-leader-loss", duration);
  sc.faults.clear();
  return sc;
}

std::string independent_bytes(const fs::Scenario& sc) {
  fsim::Simulation sim(sc);
  ft::ByteCapture capture;
  sim.add_observer(capture);
  sim.run();
  return capture.bytes + ft::final_bytes(sim);
}

/// A ring of n followers behind a moving leader, L = 2.6 m, with `faults` (YAML).
fs::Scenario ring_with_faults(int n, const std::string& faults, double duration) {
  fs::ScenarioDocument doc = fs::ScenarioDocument::load("paper-fig5b");
  doc.set("followers", "{count: " + std::to_string(n) + ", layout: ring}");
  doc.set("formation.spacing", "2.6");
  doc.set("duration", std::to_string(duration));
  doc.set("faults", faults);
  return doc.resolve();
}

}  // namespace

// Two simulations of one model, stepped in turn (so that any state shared through the model
// would show), give exactly the bytes of simulations built from the scenario: faults and a
// successor, a lossy radio, SLAM with an outage.
TEST(Model, SimulationsSharingOneModelGiveTheBytesOfIndependentOnes) {
  for (const char* name : {"fault-leader-loss", "comms-degraded", "slam-outage"}) {
    SCOPED_TRACE(name);
    const fs::Scenario sc = builtin(name, 50.0);
    const std::shared_ptr<const fsim::Model> model = fsim::Model::compile(sc);
    fsim::Simulation a(model), b(model);
    ft::ByteCapture capture_a, capture_b;
    a.add_observer(capture_a);
    b.add_observer(capture_b);
    while (a.step() == fsim::Status::running && b.step() == fsim::Status::running) {
    }
    b.run();
    EXPECT_EQ(a.model(), model);
    const std::string expected = independent_bytes(sc);
    ASSERT_GT(expected.size(), 1000u);
    EXPECT_TRUE(capture_a.bytes + ft::final_bytes(a) == expected);
    EXPECT_TRUE(capture_b.bytes + ft::final_bytes(b) == expected);
  }
}

TEST(Model, CompileValidatesAndResolvesTheFaultSchedule) {
  fs::Scenario bad = builtin("fault-leader-loss", 10.0);
  bad.dt.control = -1.0;
  EXPECT_THROW(fsim::Model::compile(bad), fs::ScenarioError);
  EXPECT_THROW({ fsim::Simulation null_model{std::shared_ptr<const fsim::Model>()}; },
               std::invalid_argument);

  const auto model = fsim::Model::compile(builtin("fault-leader-loss", 100.0));
  ASSERT_EQ(model->faults.size(), 1u);
  EXPECT_EQ(model->faults[0].robot, model->find_robot("leader"));
  EXPECT_EQ(model->faults[0].successor, model->find_robot("follower1"));
  EXPECT_EQ(model->faults[0].tick, 4500);  // 45 s at dt.control = 10 ms
  EXPECT_EQ(model->total_ticks, 10000);
}

TEST(Model, RobotIdsFindViewAndReplaceControllers) {
  fsim::Simulation sim(builtin("fault-leader-loss", 46.0));
  const std::optional<fsim::RobotId> follower = sim.find_robot("follower2");
  ASSERT_TRUE(follower.has_value());
  EXPECT_TRUE(follower->valid());
  EXPECT_FALSE(fsim::RobotId().valid());
  EXPECT_EQ(follower->index(), 2u);
  EXPECT_EQ(*follower, fsim::RobotId(2));
  EXPECT_LT(fsim::RobotId(1), *follower);
  EXPECT_FALSE(sim.find_robot("nobody").has_value());
  EXPECT_EQ(&sim.robot(*follower), &sim.robots()[2]);
  EXPECT_EQ(sim.robot(*follower).name, "follower2");
  EXPECT_THROW(sim.robot(fsim::RobotId()), std::invalid_argument);
  EXPECT_THROW(sim.robot(fsim::RobotId(99)), std::invalid_argument);

  const fleetform::control::DynamicControllerConfig pd =
      fleetform::control::dynamic_controller_config("pd");
  EXPECT_THROW(sim.set_controller(fsim::RobotId(), nullptr), std::invalid_argument);
  sim.set_controller(*follower, fleetform::control::make_controller(pd, {}, 1), "mine");
  EXPECT_EQ(sim.robot(*follower).controller, "mine");

  // The leader's fault at 45 s names both robots by handle too.
  bool seen = false;
  while (sim.step() == fsim::Status::running) {
    for (const fsim::FaultEvent& e : sim.fault_events()) {
      seen = true;
      EXPECT_EQ(e.robot_id, sim.find_robot("leader"));
      EXPECT_EQ(e.successor_id, sim.find_robot("follower1"));
      EXPECT_EQ(e.robot, e.robot_id.as_int());
      EXPECT_EQ(e.successor, e.successor_id.as_int());
    }
  }
  EXPECT_TRUE(seen);
}

// t / dt beyond the range of long long (1e17 s at 10 ms is 1e19 ticks) or far beyond the run:
// advance_to steps to the end. Before, the conversion overflowed and nothing was stepped.
TEST(Model, AdvanceToFarBeyondTheRunStepsToTheEnd) {
  for (double t : {1e17, 1e300, 3.0}) {
    SCOPED_TRACE(t);
    fsim::Simulation sim(no_faults(2.0));
    EXPECT_EQ(sim.advance_to(t), fsim::Status::finished);
    EXPECT_EQ(sim.tick(), 200);
  }
  fsim::Simulation sim(no_faults(2.0));
  EXPECT_EQ(sim.advance_to(-1e300), fsim::Status::running);
  EXPECT_EQ(sim.tick(), 0);
  EXPECT_EQ(sim.advance_to(1.0), fsim::Status::running);
  EXPECT_EQ(sim.tick(), 100);
  EXPECT_THROW(sim.advance_to(std::numeric_limits<double>::infinity()), std::invalid_argument);
}

// Two followers, one removed: the polygon in force for the one left is target_radius(L, 1) = L,
// as it would be for a formation of one follower from the start (it was L/2 after a fault).
TEST(Model, OneFollowerLeftAfterAFaultKeepsTheRadiusOfOneFollower) {
  const fs::Scenario sc = ring_with_faults(2, "[{robot: follower2, at: 5.0, kind: remove}]", 6.0);
  fsim::Simulation sim(sc);
  sim.advance_to(4.0);
  EXPECT_DOUBLE_EQ(sim.metrics().formation->target_radius_m,
                   fleetform::formation::target_radius(2.6, 2));
  sim.run();
  EXPECT_DOUBLE_EQ(sim.metrics().formation->target_radius_m, 2.6);
  EXPECT_DOUBLE_EQ(fleetform::formation::target_radius(2.6, 1), 2.6);
}

// follower1 is removed at 5 s and named as the successor of the leader that stops at 10 s. If
// the scenario is accepted, follower1 must not take over; refusing it up front is as good.
TEST(Model, AnAbsentSuccessorIsNeverPromoted) {
  fs::Scenario sc = builtin("fault-leader-loss", 12.0);
  sc.faults = {{"follower1", 5.0, fs::FaultKind::remove, ""},
               {"leader", 10.0, fs::FaultKind::stop, "follower1"}};
  try {
    fsim::Simulation sim(sc);
    bool leader_fault = false;
    while (sim.step() == fsim::Status::running) {
      for (const fsim::FaultEvent& e : sim.fault_events()) {
        if (e.robot != 0) continue;
        leader_fault = true;
        EXPECT_EQ(e.successor, -1);
        EXPECT_FALSE(e.successor_id.valid());
      }
    }
    EXPECT_TRUE(leader_fault);
    const auto follower1 = sim.find_robot("follower1");
    ASSERT_TRUE(follower1.has_value());
    EXPECT_EQ(sim.robot(*follower1).role, fsim::Role::follower);
    EXPECT_FALSE(sim.robot(*follower1).in_world);
  } catch (const fs::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("successor"), std::string::npos) << e.what();
  }
}
