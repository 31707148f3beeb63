#include <gtest/gtest.h>

#include <cmath>

#include "sim_fixture.hpp"

namespace ft = fleetform::testing;
namespace fs = fleetform::scenario;

namespace {
fs::Scenario builtin(const char* name) {
  return fs::parse_scenario(fs::find_builtin(name)->yaml, name);
}

std::string without_wall_time(std::string json) {
  const std::size_t at = json.find("\"wall_time_s\"");
  const std::size_t end = json.find('\n', at);
  return json.erase(at, end - at);
}
}  // namespace

TEST(Simulation, TrackCircleWritesTheThreeFilesAndTracks) {
  fs::Scenario sc = builtin("track-circle");
  const auto dir = ft::fresh_dir("track-circle");
  const auto result = ft::run_quiet(sc, dir);
  ASSERT_FALSE(result.diverged) << result.message;
  for (const char* f : {"scenario.yaml", "robots.csv", "metrics.json", "fleet.csv", "nn.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  }
  const std::string csv = ft::read_file(dir / "robots.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "t,robot,role,x,y,theta,v,omega,px,py,pdx,pdy,tau_r,tau_l");
  // 80 s at 0.05 s per row, one robot, plus the row at t = 0 and the header.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 1601);
  // The NN controller tracks the circle under unknown friction and disturbance: second-half
  // RMS a few millimetres at most (about 1 mm: docs/design.md §3.4).
  EXPECT_LT(result.metrics["tracking"]["rms_second_half_m"].get<double>(), 0.005);
  EXPECT_TRUE(result.metrics["formation"].is_null());
  EXPECT_TRUE(result.metrics["slam"].is_null());
  // The resolved scenario that ran reads back as the same scenario.
  const fs::Scenario again = fs::parse_scenario(ft::read_file(dir / "scenario.yaml"), "resolved");
  EXPECT_EQ(fs::to_yaml(again), fs::to_yaml(sc));
}

TEST(Simulation, SameSeedGivesByteIdenticalOutput) {
  fs::Scenario sc = builtin("paper-fig5b");
  sc.duration = 10.0;
  sc.formation.sensing_noise = 0.01;
  const auto a = ft::fresh_dir("determinism-a");
  const auto b = ft::fresh_dir("determinism-b");
  ft::run_quiet(sc, a);
  ft::run_quiet(sc, b);
  for (const char* f : {"robots.csv", "formation.csv", "nn.csv", "scenario.yaml", "fleet.csv"}) {
    EXPECT_EQ(ft::read_file(a / f), ft::read_file(b / f)) << f;
  }
  EXPECT_EQ(without_wall_time(ft::read_file(a / "metrics.json")),
            without_wall_time(ft::read_file(b / "metrics.json")));
  sc.seed = 2;
  const auto c = ft::fresh_dir("determinism-c");
  ft::run_quiet(sc, c);
  EXPECT_NE(ft::read_file(a / "robots.csv"), ft::read_file(c / "robots.csv"));
}

TEST(Simulation, SwitchingTheDynamicControllerChangesTheResult) {
  // Same feedback gain, unknown friction and disturbance: the NN tracks clearly better than PD.
  fs::Scenario nn = builtin("track-circle");
  fs::Scenario pd = nn;
  pd.robots[0].control.dynamic = fleetform::control::dynamic_controller_config("pd");
  const auto nn_result = ft::run_quiet(nn, ft::fresh_dir("switch-nn"));
  const auto pd_result = ft::run_quiet(pd, ft::fresh_dir("switch-pd"));
  const double nn_rms = nn_result.metrics["tracking"]["rms_second_half_m"].get<double>();
  const double pd_rms = pd_result.metrics["tracking"]["rms_second_half_m"].get<double>();
  EXPECT_LT(3.0 * nn_rms, pd_rms) << nn_rms << " vs " << pd_rms;
}

TEST(Simulation, DivergingRunStopsWithAMessageAndKeepsItsRows) {
  // A PD gain far beyond what 10 ms RK4 physics can integrate: the velocity loop blows up.
  fs::Scenario sc = builtin("track-circle");
  sc.dt = {0.05, 0.05, 0.05};
  sc.robots[0].control.dynamic = fleetform::control::dynamic_controller_config("pd");
  sc.robots[0].control.dynamic.params["k4"] = fleetform::control::vec2_value(5000.0, 5000.0);
  sc.robots[0].params.max_wheel_torque = 1e12;
  const auto dir = ft::fresh_dir("diverge");
  const auto result = ft::run_quiet(sc, dir);
  ASSERT_TRUE(result.diverged);
  EXPECT_NE(result.message.find("diverged"), std::string::npos);
  EXPECT_LT(result.stopped_at_s, sc.duration);
  const std::string csv = ft::read_file(dir / "robots.csv");
  EXPECT_GT(std::count(csv.begin(), csv.end(), '\n'), 2);
  EXPECT_EQ(csv.find("nan"), std::string::npos) << "rows after divergence must not be written";
  const std::string metrics = ft::read_file(dir / "metrics.json");
  EXPECT_NE(metrics.find("\"diverged\": true"), std::string::npos);
}

TEST(Simulation, ReusedFolderKeepsNoStaleFilesOfAnEarlierRun) {
  const auto dir = ft::fresh_dir("reuse");
  fs::Scenario slam = builtin("paper-fig6");
  slam.duration = 2.0;
  ft::run_quiet(slam, dir);
  ASSERT_TRUE(std::filesystem::exists(dir / "slam.csv"));
  std::ofstream(dir / "notes.txt") << "mine";
  fs::Scenario plain = builtin("track-circle");
  plain.duration = 2.0;
  ft::run_quiet(plain, dir);
  EXPECT_FALSE(std::filesystem::exists(dir / "slam.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir / "formation.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "notes.txt"));  // not ours: kept
}
