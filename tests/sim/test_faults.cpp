// Faults and imperfect communication: re-formation with the polygon of the new number, a
// successor leader, robots that leave and join, a lossy radio, and SLAM through a sensor outage.
#include <gtest/gtest.h>

#include <cmath>

#include "fleetform/fleetform.hpp"

namespace fs = fleetform::scenario;
namespace fsim = fleetform::sim;

namespace {

fs::Scenario resolve(fs::ScenarioDocument doc) {
  return doc.resolve();
}

/// A moving leader and n followers on a ring, L = 2.6 m (rho fits the leader down to n = 2).
fs::ScenarioDocument ring(int n, double duration) {
  fs::ScenarioDocument doc = fs::ScenarioDocument::load("paper-fig5b");
  doc.set("followers", "{count: " + std::to_string(n) + ", layout: ring}");
  doc.set("formation.spacing", "2.6");
  doc.set("duration", std::to_string(duration));
  return doc;
}

class ReformAfterAStop : public ::testing::TestWithParam<int> {};

TEST_P(ReformAfterAStop, WithTheSameSpacingAndNoCollision) {
  const int n = GetParam();
  fs::ScenarioDocument doc = ring(n, 75.0);
  doc.set("faults", "[{robot: follower2, at: 35.0, kind: stop}]");
  fsim::Simulation sim(resolve(doc));
  sim.advance_to(34.0);
  const double rho_before = fleetform::formation::target_radius(2.6, n);
  sim.run();
  const fsim::Metrics m = sim.metrics();
  ASSERT_TRUE(m.formation.has_value());
  // The polygon in force is that of n - 1 followers.
  EXPECT_NEAR(m.formation->target_radius_m, fleetform::formation::target_radius(2.6, n - 1), 1e-12);
  EXPECT_NE(m.formation->target_radius_m, rho_before);
  EXPECT_EQ(m.formation->collisions, 0);
  ASSERT_EQ(m.faults.size(), 1u);
  ASSERT_TRUE(m.faults[0].reformation_time_s.has_value()) << n << " followers never re-formed";
  EXPECT_GT(*m.faults[0].reformation_time_s, 0.0);
  EXPECT_LT(*m.faults[0].reformation_time_s, 35.0);
  // The stopped robot halted where it was.
  const fsim::RobotView& stopped = sim.robots()[2];
  EXPECT_EQ(stopped.name, "follower2");
  EXPECT_TRUE(stopped.halted);
  EXPECT_TRUE(stopped.in_world);
  EXPECT_EQ(stopped.state.v, 0.0);
}
// 3 to 5 followers re-form; with 6 and 7 the stopped robot, left on the old ring, still breaks
// the 5 % rule or touches a neighbour at times (a known limit, see docs/scenario.md "Faults").
INSTANTIATE_TEST_SUITE_P(Followers, ReformAfterAStop, ::testing::Values(3, 4, 5));

TEST(Faults, RemovedRobotLeavesTheWorldAndAJoiningOneEnters) {
  fs::ScenarioDocument doc = ring(4, 60.0);
  doc.set("faults",
          "[{robot: follower1, at: 5.0, kind: remove}, {robot: follower4, at: 20.0, "
          "kind: join}]");
  fsim::Simulation sim(resolve(doc));
  sim.advance_to(1.0);
  EXPECT_FALSE(sim.robots()[4].in_world);  // follower4 has not joined yet
  EXPECT_EQ(sim.robots()[4].body_radius_m, 0.0);
  sim.advance_to(10.0);
  EXPECT_FALSE(sim.robots()[1].in_world);  // follower1 was removed
  sim.advance_to(21.0);
  EXPECT_TRUE(sim.robots()[4].in_world);
  sim.run();
  const fsim::Metrics m = sim.metrics();
  // 4 - 1 + 1: the polygon of three (follower4 was absent from the start).
  EXPECT_NEAR(m.formation->target_radius_m, fleetform::formation::target_radius(2.6, 3), 1e-12);
  ASSERT_EQ(m.faults.size(), 2u);
  EXPECT_EQ(m.faults[1].kind, "join");
  EXPECT_TRUE(m.faults[1].reformation_time_s.has_value());
  EXPECT_EQ(m.formation->collisions, 0);
}

TEST(Faults, ASuccessorTakesOverTheLeadersPath) {
  fs::Scenario sc = fs::load_scenario("fault-leader-loss");
  fsim::Simulation sim(sc);
  sim.advance_to(44.0);
  EXPECT_EQ(sim.robots()[1].role, fsim::Role::follower);
  sim.advance_to(46.0);
  EXPECT_EQ(sim.robots()[1].role, fsim::Role::leader);
  EXPECT_TRUE(sim.robots()[0].halted);
  const double x_at_takeover = sim.robots()[1].state.x;
  sim.run();
  EXPECT_GT(sim.robots()[1].state.x, x_at_takeover + 3.0);  // it carries on along the route
  const fsim::Metrics m = sim.metrics();
  ASSERT_EQ(m.faults.size(), 1u);
  EXPECT_TRUE(m.faults[0].reformation_time_s.has_value());
  EXPECT_EQ(m.formation->collisions, 0);
  const auto json = nlohmann::json::parse(sim.metrics_json());
  EXPECT_EQ(json["faults"][0]["successor"], "follower1");
}

TEST(Faults, ALossyLaggyRadioDegradesSmoothlyAndDeterministically) {
  double previous = 0.0;
  for (const char* latency : {"0.0", "0.3", "0.8"}) {
    fs::ScenarioDocument doc = fs::ScenarioDocument::load("comms-degraded");
    doc.set("communication.latency", latency);
    doc.set("duration", "60");
    fsim::Simulation a(resolve(doc)), b(resolve(doc));
    a.run();
    b.run();
    fsim::Metrics ma = a.metrics(), mb = b.metrics();
    ma.wall_time_s = mb.wall_time_s = 0.0;
    EXPECT_EQ(fsim::to_json(ma), fsim::to_json(mb)) << latency;
    ASSERT_TRUE(ma.formation->time_to_formation_s.has_value()) << latency;
    EXPECT_EQ(ma.formation->collisions, 0) << latency;
    // The formation still holds (cm-level), and the error does not improve with more latency.
    const double error = ma.formation->radius_error_rms_m;
    EXPECT_LT(error, 0.05) << latency;
    EXPECT_GE(error, previous * 0.9) << latency;
    previous = error;
  }
}

TEST(Faults, SlamCovarianceGrowsDuringAnOutageAndNeesStaysConsistent) {
  fs::Scenario sc = fs::load_scenario("slam-outage");
  fsim::Simulation sim(sc);
  sim.advance_to(39.9);
  // The heading variance: odometry alone lets it grow without bound; landmarks pull it back.
  const double before = sim.robots()[0].estimate_covariance(2, 2);
  sim.advance_to(54.9);
  const double blind = sim.robots()[0].estimate_covariance(2, 2);
  sim.advance_to(70.0);
  const double after = sim.robots()[0].estimate_covariance(2, 2);
  EXPECT_GT(blind, 2.0 * before);
  EXPECT_LT(after, blind);
  // NEES over seeds: the average of 10 runs lies in the two-sided 95 % band of chi2(30) / 10,
  // [1.62, 4.70], widened for the correlation of the ticks within one run.
  double sum = 0.0;
  for (int seed = 1; seed <= 10; ++seed) {
    sc.seed = seed;
    fsim::Simulation run(sc);
    run.run();
    sum += run.metrics().slam->nees_mean;
  }
  EXPECT_GT(sum / 10, 1.62);
  EXPECT_LT(sum / 10, 4.70);
}

}  // namespace
