// Faults and imperfect communication: re-formation with the polygon of the new number, a
// successor leader, robots that leave and join, a lossy radio, and SLAM through a sensor outage.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <tuple>
#include <vector>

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

/// A leader on a straight line along +x at 0.3 m/s and n followers on a ring, L = 2.6 m: the
/// formation drives past (and, for a stop, over) wherever a robot fell out.
fs::ScenarioDocument straight(int n, double duration) {
  fs::ScenarioDocument doc = ring(n, duration);
  doc.set("leader.path", "{type: waypoints, waypoints: [[2.0, 2.0], [40.0, 2.0]], speed: 0.3}");
  return doc;
}

constexpr double kFaultAt_s = 35.0;  // stop and remove; the formation has long formed by then
constexpr double kJoinAt_s = 20.0;   // join: early enough to catch up within the run
constexpr double kRunEnd_s = 80.0;

/// The follower that sits farthest to the side of the leader's line at the fault time. It is the
/// one to stop: the whole side of the formation then has to pass it, but the leader, which
/// follows its path whatever is on it (docs/scenario.md), does not run into it. Ties: lowest
/// index.
std::string side_follower(int n) {
  fsim::Simulation sim(resolve(straight(n, kRunEnd_s)));
  sim.advance_to(kFaultAt_s);
  const auto& robots = sim.robots();
  const double leader_y = robots[0].control_point.y();
  std::size_t best = 1;
  for (std::size_t i = 1; i < robots.size(); ++i) {
    if (std::abs(robots[i].control_point.y() - leader_y) >
        std::abs(robots[best].control_point.y() - leader_y) + 1e-9) {
      best = i;
    }
  }
  return robots[best].name;
}

using FaultCase = std::tuple<int, const char*>;  // followers in the scenario, fault kind
class ReformAfterAFault : public ::testing::TestWithParam<FaultCase> {};

// Every formation size 3 to 7 and every fault kind: the polygon in force changes at the fault
// tick (n - 1 followers after a stop or a remove; n after follower n joins a formation of n - 1),
// nobody touches (no contact event, smallest axle distance at least one body diameter), and the
// formation is in formation again, by the 5 % rule, within a stated bound.
TEST_P(ReformAfterAFault, AtTheFaultTickWithoutContactWithinTheBound) {
  const auto [n, kind] = GetParam();
  const std::string k = kind;
  const bool join = k == "join";
  const double at = join ? kJoinAt_s : kFaultAt_s;
  const std::string robot =
      k == "stop" ? side_follower(n) : (join ? "follower" + std::to_string(n) : "follower2");
  fs::ScenarioDocument doc = straight(n, kRunEnd_s);
  doc.set("faults", "[{robot: " + robot + ", at: " + std::to_string(at) + ", kind: " + k + "}]");
  fsim::Simulation sim(resolve(doc));
  const double rho_before = fleetform::formation::target_radius(2.6, join ? n - 1 : n);
  const double rho_after = fleetform::formation::target_radius(2.6, join ? n : n - 1);
  sim.advance_to(at - 0.01);  // the last tick before the fault
  EXPECT_NEAR(sim.metrics().formation->target_radius_m, rho_before, 1e-12);
  EXPECT_TRUE(sim.metrics().faults.empty());
  sim.advance_to(at);  // the fault tick
  EXPECT_NEAR(sim.metrics().formation->target_radius_m, rho_after, 1e-12);
  ASSERT_EQ(sim.metrics().faults.size(), 1u);
  sim.run();
  const fsim::Metrics m = sim.metrics();
  ASSERT_TRUE(m.formation.has_value());
  EXPECT_NEAR(m.formation->target_radius_m, rho_after, 1e-12);
  EXPECT_EQ(m.formation->collisions, 0) << robot;
  EXPECT_EQ(m.safety.obstacle_collisions, 0);
  const double body_diameter = 2.0 * sim.robots()[1].body_radius_m;
  ASSERT_TRUE(m.formation->min_robot_distance_m.has_value());
  EXPECT_GE(*m.formation->min_robot_distance_m, body_diameter) << robot;
  ASSERT_EQ(m.faults.size(), 1u);
  ASSERT_TRUE(m.faults[0].reformation_time_s.has_value())
      << n << " followers, " << k << " of " << robot << ": never re-formed";
  // Bounds, about 1.5 times the slowest measured case (n = 3 to 7, seed 1): a stop 12.2 s (the
  // formation has to drive over the stopped body), a remove 6.6 s, a join 23.5 s (the newcomer
  // starts some 6 m behind the moving formation and catches up at 0.6 - 0.3 m/s).
  const double bound_s = k == "stop" ? 20.0 : (k == "remove" ? 10.0 : 35.0);
  EXPECT_GT(*m.faults[0].reformation_time_s, 0.0);
  EXPECT_LT(*m.faults[0].reformation_time_s, bound_s) << n << " followers, " << k;
  if (k == "stop") {
    for (const fsim::RobotView& r : sim.robots()) {
      if (r.name != robot) continue;
      EXPECT_TRUE(r.halted);  // it halted where it was and stays in the world
      EXPECT_TRUE(r.in_world);
      EXPECT_EQ(r.state.v, 0.0);
    }
  }
}
INSTANTIATE_TEST_SUITE_P(FollowersAndKinds, ReformAfterAFault,
                         ::testing::Combine(::testing::Values(3, 4, 5, 6, 7),
                                            ::testing::Values("stop", "remove", "join")),
                         [](const ::testing::TestParamInfo<FaultCase>& info) {
                           return std::to_string(std::get<0>(info.param)) + "_" +
                                  std::get<1>(info.param);
                         });

// fixed_orientation: the polygon's slots are numbered; after a fault the slots of the new number
// are assigned again, else (5 followers, one removed) slot 4 of the old pentagon would be slot 0
// of the new square, and two followers would go for it. At the end every follower sits on its
// own slot of the square in force.
TEST(Faults, FixedOrientationSlotsAreAssignedAgainAfterAFault) {
  fs::ScenarioDocument doc = straight(5, kRunEnd_s);
  doc.set("formation.fixed_orientation", "true");
  doc.set("formation.orientation", "0.3");
  doc.set("faults", "[{robot: follower2, at: " + std::to_string(kFaultAt_s) + ", kind: remove}]");
  fsim::Simulation sim(resolve(doc));
  sim.run();
  const fsim::Metrics m = sim.metrics();
  ASSERT_EQ(m.faults.size(), 1u);
  ASSERT_TRUE(m.faults[0].reformation_time_s.has_value());
  EXPECT_EQ(m.formation->collisions, 0);
  const double rho = fleetform::formation::target_radius(2.6, 4);
  const auto& robots = sim.robots();
  const fleetform::Vec2 centre = robots[0].control_point;
  std::vector<int> taken(4, 0);
  for (const fsim::RobotView& r : robots) {
    if (r.role != fsim::Role::follower || !r.in_world) continue;
    int nearest = -1;
    double best = 1e300;
    for (int k = 0; k < 4; ++k) {
      const double d =
          (r.control_point - fleetform::formation::slot_position(centre, rho, 0.3, 4, k)).norm();
      if (d < best) best = d, nearest = k;
    }
    EXPECT_LT(best, 0.05 * rho) << r.name << " is not on a slot of the square";
    ++taken[static_cast<std::size_t>(nearest)];
  }
  EXPECT_EQ(taken, std::vector<int>(4, 1));  // one follower per slot
}

// The rounded path of paper-fig5b with the original choice of robot (follower2, which ends up
// inside the formation's turn): the formation drives over the stopped body and re-forms for every
// size in which the leader's own path misses it (with 7 followers the leader, which does not
// avoid anything, drives into it).
class ReformAfterAStopInATurn : public ::testing::TestWithParam<int> {};
TEST_P(ReformAfterAStopInATurn, FollowersDoNotTouchIt) {
  const int n = GetParam();
  fs::ScenarioDocument doc = ring(n, 75.0);
  doc.set("faults", "[{robot: follower2, at: 35.0, kind: stop}]");
  fsim::Simulation sim(resolve(doc));
  sim.run();
  const fsim::Metrics m = sim.metrics();
  EXPECT_EQ(m.formation->collisions, 0);
  ASSERT_TRUE(m.faults[0].reformation_time_s.has_value()) << n << " followers never re-formed";
  EXPECT_LT(*m.faults[0].reformation_time_s, 35.0);
}
INSTANTIATE_TEST_SUITE_P(Followers, ReformAfterAStopInATurn, ::testing::Values(3, 4, 5, 6));

TEST(Faults, InASquadReformThatSquadOnly) {
  fs::ScenarioDocument doc = straight(5, 80.0);
  doc.set("squads", "{count: 2, columns: 1, offset: [0, 14]}");
  doc.set("faults",
          "[{robot: follower2-2, at: 30.0, kind: stop}, {robot: follower4-1, at: 40.0, kind: "
          "remove}]");
  fsim::Simulation sim(resolve(doc));
  sim.run();
  const fsim::Metrics m = sim.metrics();
  EXPECT_EQ(m.formation->followers, 8);
  EXPECT_EQ(m.formation->collisions, 0);
  ASSERT_EQ(m.faults.size(), 2u);
  // Each fault is timed on its own squad: squad 1's remove does not restart squad 2's recovery.
  ASSERT_TRUE(m.faults[0].reformation_time_s.has_value());
  ASSERT_TRUE(m.faults[1].reformation_time_s.has_value());
  EXPECT_LT(*m.faults[0].reformation_time_s, 10.0);  // measured 8.9 s
  EXPECT_LT(*m.faults[1].reformation_time_s, 10.0);  // measured 5.25 s
  for (const fsim::RobotView& r : sim.robots()) {
    EXPECT_EQ(r.halted, r.name == "follower2-2" || r.name == "follower4-1") << r.name;
  }
}

/// The problems of a scenario document that does not resolve (none if it does).
std::vector<fs::Diagnostic> problems_of(const fs::ScenarioDocument& doc) {
  try {
    doc.resolve();
  } catch (const fs::ScenarioError& e) {
    return e.diagnostics();
  }
  return {};
}

TEST(Faults, InASquadNameTheSquadsRobot) {
  fs::ScenarioDocument doc = straight(4, 40.0);
  doc.set("squads", "{count: 2}");
  doc.set("faults", "[{robot: follower2, at: 10.0, kind: stop}]");
  const std::vector<fs::Diagnostic> problems = problems_of(doc);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].key, "faults[0].robot");
  EXPECT_NE(problems[0].message.find("follower2-1"), std::string::npos) << problems[0].message;
  doc.set("faults", "[{robot: leader-1, at: 10.0, kind: stop, successor: follower1-2}]");
  const std::vector<fs::Diagnostic> other = problems_of(doc);
  ASSERT_EQ(other.size(), 1u);
  EXPECT_EQ(other[0].key, "faults[0].successor");
  doc.set("faults", "[{robot: leader-2, at: 10.0, kind: stop, successor: follower1-2}]");
  EXPECT_TRUE(problems_of(doc).empty());
}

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
  // The stopped leader no longer counts as tracking its path (its path went on without it: 5 m
  // of "error" when it did); the successor, on the shifted path, does, and tracks it closely.
  EXPECT_LT(m.tracking.rms_second_half_m, 0.05);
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

// The formation error grows with the broadcast's latency (the followers' feed-forward is the
// broadcast, docs/design.md §4.5): the mean over 3 seeds rises at every step of the grid, and
// by more than half from 0 to 0.4 s (measured, 5 seeds: 2.2, 3.2, 4.4, 8.2 mm;
// docs/studies.md "comms-latency"). A radio whose latency was ignored gives equal means.
TEST(Faults, FormationErrorGrowsWithTheLatency) {
  std::vector<double> means;
  for (const char* latency : {"0.0", "0.1", "0.2", "0.4"}) {
    double sum = 0.0;
    for (int seed = 1; seed <= 3; ++seed) {
      fs::ScenarioDocument doc = fs::ScenarioDocument::load("comms-degraded");
      doc.set("communication.latency", latency);
      doc.set("seed", std::to_string(seed));
      fsim::Simulation sim(resolve(doc));
      sim.run();
      ASSERT_EQ(sim.status(), fsim::Status::finished) << latency;
      sum += sim.metrics().formation->radius_error_rms_m;
    }
    means.push_back(sum / 3.0);
  }
  for (std::size_t k = 1; k < means.size(); ++k) {
    EXPECT_GT(means[k], means[k - 1]) << "latency step " << k;
  }
  EXPECT_GT(means.back(), 1.5 * means.front());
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
