// The engine's event views (Simulation::fault_events(), message_events()) and the files
// RunFolderWriter writes from them: events.csv and messages.csv (docs/outputs.md).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "fleetform/fleetform.hpp"
#include "sim_fixture.hpp"

namespace fs = fleetform::scenario;
namespace fsim = fleetform::sim;
namespace ft = fleetform::testing;
using fleetform::Vec2;

namespace {

/// A CSV file as rows of fields (the header row first).
std::vector<std::vector<std::string>> read_csv(const std::filesystem::path& file) {
  std::istringstream in(ft::read_file(file));
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::istringstream l(line);
    std::string f;
    while (std::getline(l, f, ',')) fields.push_back(f);
    if (!line.empty() && line.back() == ',') fields.emplace_back();
    rows.push_back(fields);
  }
  return rows;
}

/// Collects every event the engine reports, at t = 0 (on_start) and after every tick.
struct EventLog final : fsim::Observer {
  std::vector<fsim::FaultEvent> faults;
  std::vector<fsim::MessageEvent> messages;
  void take(const fsim::Simulation& sim) {
    for (const fsim::FaultEvent& f : sim.fault_events()) faults.push_back(f);
    for (const fsim::MessageEvent& m : sim.message_events()) messages.push_back(m);
  }
  void on_start(const fsim::Simulation& sim) override { take(sim); }
  void on_tick(const fsim::Simulation& sim) override { take(sim); }
};

int index_of(const fsim::Simulation& sim, const std::string& name) {
  for (std::size_t i = 0; i < sim.robots().size(); ++i)
    if (sim.robots()[i].name == name) return static_cast<int>(i);
  return -1;
}

fs::Scenario comms(double duration) {
  fs::ScenarioDocument doc = fs::ScenarioDocument::load("comms-degraded");
  doc.set("duration", std::to_string(duration));
  return doc.resolve();
}

TEST(MessageEvents, FollowTheChannelMessageForMessage) {
  const fs::Scenario sc = comms(10.0);
  fsim::Simulation sim(sc);
  EventLog log;
  sim.add_observer(log);
  sim.run();
  // The same channel on its own, with the engine's seed and stream: its sends and loss draws
  // depend on time only, so it must give the same fates in the same order.
  fleetform::formation::BroadcastChannel channel(
      sc.communication,
      fleetform::Rng::derive_seed(sc.seed + sc.communication.seed_offset, std::uint64_t{1} << 25),
      sc.dt.control);
  std::vector<fleetform::formation::OfferResult> expected;
  for (long long k = 0; k <= std::llround(sc.duration / sc.dt.control); ++k) {
    const auto r = channel.offer(k * sc.dt.control, Vec2::Zero(), Vec2::Zero());
    if (r != fleetform::formation::OfferResult::not_sent) expected.push_back(r);
  }
  ASSERT_EQ(log.messages.size(), expected.size());
  EXPECT_EQ(static_cast<long long>(log.messages.size()), channel.sent());
  EXPECT_EQ(log.messages.size(), 101u);  // 10 Hz over [0, 10] s
  long long lost = 0;
  for (std::size_t k = 0; k < log.messages.size(); ++k) {
    const fsim::MessageEvent& m = log.messages[k];
    EXPECT_NEAR(m.sent_s, 0.1 * static_cast<double>(k), 1e-9);
    EXPECT_EQ(m.group, 0);
    EXPECT_EQ(m.leader, 0);
    const bool is_lost = expected[k] == fleetform::formation::OfferResult::lost;
    EXPECT_EQ(m.status, is_lost ? fsim::MessageStatus::lost : fsim::MessageStatus::delivered) << k;
    if (is_lost) {
      ++lost;
      EXPECT_TRUE(std::isnan(m.arrival_s));
    } else {
      EXPECT_NEAR(m.arrival_s - m.sent_s, 0.2, 1e-12);
    }
  }
  EXPECT_EQ(lost, channel.lost());
  EXPECT_GT(lost, 10);  // 30 % of 101
  EXPECT_TRUE(log.faults.empty());
}

TEST(MessageEvents, MessagesCsvListsEveryMessage) {
  const fs::Scenario sc = comms(10.0);
  const auto dir = ft::fresh_dir("events-messages");
  fsim::Simulation sim(sc);
  EventLog log;
  fsim::RunFolderWriter writer(dir);
  sim.add_observer(log);
  sim.add_observer(writer);
  sim.run();
  const auto rows = read_csv(dir / "messages.csv");
  ASSERT_EQ(rows.size(), log.messages.size() + 1);
  EXPECT_EQ(rows[0],
            (std::vector<std::string>{"t_sent_s", "t_arrival_s", "group", "leader", "status"}));
  long long lost = 0;
  for (std::size_t k = 0; k < log.messages.size(); ++k) {
    const auto& r = rows[k + 1];
    ASSERT_EQ(r.size(), 5u) << k;
    const double sent = std::stod(r[0]);
    EXPECT_NEAR(sent, log.messages[k].sent_s, 1e-9);
    EXPECT_EQ(r[2], "0");
    EXPECT_EQ(r[3], "0");
    if (r[4] == "lost") {
      ++lost;
      EXPECT_EQ(r[1], "nan");
    } else {
      EXPECT_EQ(r[4], "delivered");
      EXPECT_NEAR(std::stod(r[1]) - sent, sc.communication.latency, 1e-9);
    }
  }
  long long logged_lost = 0;
  for (const auto& m : log.messages) logged_lost += m.status == fsim::MessageStatus::lost;
  EXPECT_EQ(lost, logged_lost);
  EXPECT_FALSE(std::filesystem::exists(dir / "events.csv"));  // no faults, no outages
}

TEST(FaultEvents, ReportTheTickEachFaultTookEffectAt) {
  fs::ScenarioDocument doc = fs::ScenarioDocument::load("paper-fig5b");
  doc.set("duration", "9");
  // The schedule ends with two followers, whose polygon (rho = L / 2) must clear the leader's body.
  doc.set("formation.spacing", "2.6");
  // 3.003 s takes effect at the next control tick, 3.01 s.
  doc.set("faults",
          "[{robot: follower2, at: 3.003, kind: stop}, {robot: follower3, at: 6.0, kind: remove},"
          " {robot: leader, at: 8.0, kind: stop, successor: follower1}]");
  const fs::Scenario sc = doc.resolve();
  const auto dir = ft::fresh_dir("events-faults");
  fsim::Simulation sim(sc);
  EventLog log;
  fsim::RunFolderWriter writer(dir);
  sim.add_observer(log);
  sim.add_observer(writer);
  sim.run();
  const int f1 = index_of(sim, "follower1"), f2 = index_of(sim, "follower2");
  const int f3 = index_of(sim, "follower3"), leader = index_of(sim, "leader");
  ASSERT_EQ(log.faults.size(), 3u);
  EXPECT_NEAR(log.faults[0].t_s, 3.01, 1e-9);
  EXPECT_EQ(log.faults[0].robot, f2);
  EXPECT_EQ(log.faults[0].kind, fs::FaultKind::stop);
  EXPECT_EQ(log.faults[0].successor, -1);
  EXPECT_NEAR(log.faults[1].t_s, 6.0, 1e-9);
  EXPECT_EQ(log.faults[1].robot, f3);
  EXPECT_EQ(log.faults[1].kind, fs::FaultKind::remove);
  EXPECT_NEAR(log.faults[2].t_s, 8.0, 1e-9);
  EXPECT_EQ(log.faults[2].robot, leader);
  EXPECT_EQ(log.faults[2].successor, f1);
  EXPECT_TRUE(log.messages.empty());  // the radio is ideal
  EXPECT_FALSE(std::filesystem::exists(dir / "messages.csv"));

  const auto rows = read_csv(dir / "events.csv");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"t_s", "t_end_s", "kind", "robot", "successor"}));
  EXPECT_EQ(rows[1], (std::vector<std::string>{"3.01", "nan", "stop", std::to_string(f2), "-1"}));
  EXPECT_EQ(rows[2], (std::vector<std::string>{"6", "nan", "remove", std::to_string(f3), "-1"}));
  EXPECT_EQ(rows[3], (std::vector<std::string>{"8", "nan", "stop", std::to_string(leader),
                                               std::to_string(f1)}));
}

TEST(FaultEvents, JoinIsReportedWhenTheRobotEnters) {
  fs::ScenarioDocument doc = fs::ScenarioDocument::load("paper-fig5b");
  doc.set("duration", "3");
  doc.set("faults", "[{robot: follower4, at: 2.0, kind: join}]");
  fsim::Simulation sim(doc.resolve());
  EventLog log;
  sim.add_observer(log);
  sim.advance_to(1.99);
  EXPECT_TRUE(log.faults.empty());
  EXPECT_FALSE(sim.robots()[index_of(sim, "follower4")].in_world);
  sim.step();
  ASSERT_EQ(sim.fault_events().size(), 1u);  // the view of the tick at 2.0 s
  EXPECT_EQ(sim.fault_events()[0].kind, fs::FaultKind::join);
  sim.step();
  EXPECT_TRUE(sim.fault_events().empty());  // events last one tick
  ASSERT_EQ(log.faults.size(), 1u);
  EXPECT_NEAR(log.faults[0].t_s, 2.0, 1e-9);
}

TEST(FaultEvents, SensorOutagesAreListedInEventsCsv) {
  fs::Scenario sc = fs::load_scenario("slam-outage");
  sc.duration = 0.5;
  const auto dir = ft::fresh_dir("events-outage");
  ft::run_quiet(sc, dir);
  const auto rows = read_csv(dir / "events.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1], (std::vector<std::string>{"40", "55", "sensor_outage", "0", "-1"}));
}

TEST(FaultEvents, RunsWithoutFaultsOrRadioWriteNeitherFile) {
  const auto dir = ft::fresh_dir("events-none");
  fs::Scenario sc = fs::load_scenario("paper-fig5b");
  sc.duration = 2.0;
  ft::run_quiet(sc, dir);
  EXPECT_TRUE(std::filesystem::exists(dir / "robots.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir / "events.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir / "messages.csv"));
}

}  // namespace
