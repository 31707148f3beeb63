// formation.adapt (shrink): a square polygon too wide for a gap between two blocks shrinks to
// the free width the leader's lidar measures, passes without touching the blocks, and grows back
// to its nominal size after the gap; the formation metrics measure it against the polygon in
// force. The same run without adaptation is the control: its followers are squeezed against the
// blocks (smaller clearance), and its metrics carry no adaptation keys.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>

#include "fleetform/formation/formation_config.hpp"
#include "fleetform/scenario/scenario.hpp"
#include "fleetform/sim/simulation.hpp"
#include "sim_fixture.hpp"

namespace fs = fleetform::scenario;
namespace fsim = fleetform::sim;
namespace ff = fleetform::formation;
namespace ft = fleetform::testing;

namespace {

// Leader along y = 0 at 0.3 m/s; between x = 12 and 16 the free half-width is 1.25 m (blocks
// from |y| = 1.25 to 3). Square, L = 2 m: rho = 1.414 m, so rho + r_f + margin = 1.76 m > 1.25:
// the nominal polygon does not fit; shrunk, rho* = 1.25 - 0.2 - 0.15 = 0.9 m does.
std::string gap_scenario(const std::string& adapt) {
  return "name: gap\n"
         "duration: 75.0\n"
         "seed: 3\n"
         "dt: {physics: 0.001, control: 0.01, log: 0.05}\n"
         "robot: {half_track: 0.15, lookahead: 0.4, body_radius: 0.2}\n"
         "control:\n"
         "  kinematic: {type: lookahead, kp: 1.0}\n"
         "  dynamic: {type: nn_velocity}\n"
         "leader:\n"
         "  type: robot\n"
         "  start: [0.0, 0.0, 0.0]\n"
         "  path: {type: waypoints, waypoints: [[0.8, 0.0], [22.0, 0.0]], speed: 0.3}\n"
         "  lidar: {beams: 180, fov_deg: 360, range: 6.0, range_noise: 0.0, rate: 10}\n"
         "followers:\n"
         "  - start: [-1.0, -1.0, 0.0]\n"
         "  - start: [-1.0, 1.0, 0.0]\n"
         "  - start: [1.0, -1.0, 0.0]\n"
         "  - start: [1.0, 1.0, 0.0]\n"
         "formation:\n"
         "  spacing: 2.0\n"
         "  obstacle_safety_distance: 0.2\n" +
         adapt +
         "world:\n"
         "  obstacles:\n"
         "    - {polygon: [[12.0, 1.25], [16.0, 1.25], [16.0, 3.0], [12.0, 3.0]]}\n"
         "    - {polygon: [[12.0, -3.0], [16.0, -3.0], [16.0, -1.25], [12.0, -1.25]]}\n";
}

const std::string kShrink = "  adapt: {mode: shrink, min_radius: 0.6, margin: 0.15}\n";

/// The validation message of a scenario, empty when it is valid.
std::string problems(const std::string& yaml) {
  try {
    (void)fs::parse_scenario(yaml, "gap.yaml");
  } catch (const fs::ScenarioError& e) {
    return std::string(e.what());
  }
  return std::string();
}

}  // namespace

/// What a run through the gap shows while the leader is between x = 12.5 and 15.5.
struct GapRun {
  double least_radius_m = 1e9;        // rho in force
  double worst_relative_error = 0.0;  // max radius error / rho in force
  int in_formation_ticks = 0, gap_ticks = 0;
  fsim::Metrics metrics;
};

GapRun run_through_gap(const std::string& adapt) {
  fsim::Simulation sim(fs::parse_scenario(gap_scenario(adapt), "gap.yaml"));
  GapRun out;
  while (sim.status() == fsim::Status::running) {
    sim.step();
    const double x = sim.robots()[0].state.x;
    const auto tick = sim.formation_tick();
    if (!tick || x < 12.5 || x > 15.5) continue;
    out.least_radius_m = std::min(out.least_radius_m, tick->target_radius_m);
    out.worst_relative_error =
        std::max(out.worst_relative_error, tick->radius_error_max_m / tick->target_radius_m);
    ++out.gap_ticks;
    if (tick->in_formation) ++out.in_formation_ticks;
  }
  out.metrics = sim.metrics();
  return out;
}

TEST(FormationAdapt, ShrinksThroughTheGapAndGrowsBack) {
  const GapRun run = run_through_gap(kShrink);
  const double nominal = ff::target_radius(2.0, 4);
  ASSERT_GT(run.gap_ticks, 100);
  // Inside the gap the polygon in force fits it: rho <= 1.25 - r_f - margin = 0.9 m.
  EXPECT_LE(run.least_radius_m, 0.9 + 1e-9);
  EXPECT_GE(run.least_radius_m, 0.6 - 1e-12);
  const fsim::Metrics& m = run.metrics;
  EXPECT_EQ(m.safety.obstacle_collisions, 0);
  EXPECT_EQ(m.formation->collisions, 0);
  ASSERT_TRUE(m.formation->adapted_time_s);
  // The leader needs (4 m + the strip ahead and behind) / 0.3 m/s near the gap, about 23 s.
  EXPECT_GT(*m.formation->adapted_time_s, 15.0);
  EXPECT_LT(*m.formation->adapted_time_s, 35.0);
  EXPECT_NEAR(*m.formation->min_radius_in_force_m, run.least_radius_m, 1e-12);
  // Grown back after the gap, and in formation around the nominal polygon by the end.
  EXPECT_DOUBLE_EQ(m.formation->target_radius_m, nominal);
  EXPECT_TRUE(m.formation->time_to_formation_s);
}

TEST(FormationAdapt, TheShrunkPolygonStaysRegularInTheGapWhereTheFixedOneIsSqueezed) {
  const GapRun shrink = run_through_gap(kShrink), fixed = run_through_gap("");
  EXPECT_FALSE(fixed.metrics.formation->adapted_time_s);  // no key without adaptation
  EXPECT_EQ(fixed.metrics.safety.obstacle_collisions, 0);
  // The fixed polygon cannot be held between the blocks: its radius errors are a large part of
  // rho; the shrunk one keeps its shape.
  EXPECT_GT(fixed.worst_relative_error, 0.2);
  EXPECT_LT(shrink.worst_relative_error, 0.5 * fixed.worst_relative_error);
  EXPECT_GT(shrink.in_formation_ticks, fixed.in_formation_ticks);
  std::printf(
      "gap: worst radius error / rho: shrink %.3f, fixed %.3f; in formation %d vs %d of "
      "%d ticks\n",
      shrink.worst_relative_error, fixed.worst_relative_error, shrink.in_formation_ticks,
      fixed.in_formation_ticks, shrink.gap_ticks);
}

TEST(FormationAdapt, ValidationNamesTheKey) {
  EXPECT_NE(problems(gap_scenario("  adapt: {mode: squeeze}\n")).find("formation.adapt.mode"),
            std::string::npos);
  EXPECT_NE(problems(gap_scenario("  adapt: {mode: shrink, min_radius: -1}\n"))
                .find("formation.adapt.min_radius"),
            std::string::npos);
  // The shrunk square's side 0.3 * sqrt(2) = 0.42 m is less than 2 r_f + body_margin = 0.5 m.
  EXPECT_NE(problems(gap_scenario("  adapt: {mode: shrink, min_radius: 0.3}\n"))
                .find("formation.adapt.min_radius"),
            std::string::npos);
  // Without a lidar on the leader there is nothing to measure the gap with.
  std::string no_lidar = gap_scenario(kShrink);
  const std::string lidar_line =
      "  lidar: {beams: 180, fov_deg: 360, range: 6.0, range_noise: 0.0, rate: 10}\n";
  no_lidar.erase(no_lidar.find(lidar_line), lidar_line.size());
  EXPECT_NE(problems(no_lidar).find("formation.adapt.mode"), std::string::npos);
}

// ---- mode column ---------------------------------------------------------------------------

namespace {

// A narrow gap: blocks from |y| = 0.6 to 3 between x = 12 and 16 (1.2 m free). The smallest
// square (rho = 0.6 m) needs 0.6 + r_f + margin = 0.95 m beside the leader; the room is
// 0.6 - 0.2 - 0.15 = 0.25 m, so only a line of robots (0.2 m bodies) fits.
std::string narrow_gap_scenario(const std::string& adapt, double duration_s = 100.0) {
  std::string yaml = gap_scenario(adapt);
  yaml.replace(yaml.find("duration: 75.0"), 14, "duration: " + std::to_string(duration_s));
  yaml.replace(yaml.find("[22.0, 0.0]"), 11, "[29.0, 0.0]");
  for (std::size_t at; (at = yaml.find("1.25]")) != std::string::npos;) yaml.replace(at, 5, "0.6]");
  return yaml;
}

const std::string kColumn =
    "  adapt: {mode: column, min_radius: 0.6, margin: 0.15, column_spacing: 1.0}\n";

/// A run through the narrow gap, tick by tick.
struct ColumnRun {
  int gap_ticks = 0, gap_ticks_in_column = 0, gap_ticks_in_formation = 0;
  double column_left_s = -1.0;        // when the followers left the line after the gap
  double back_in_formation_s = -1.0;  // the first in-formation tick after that
  double end_x_rearmost_m = 1e9;      // x of the rearmost follower at the end
  fsim::Metrics metrics;
};

ColumnRun run_through_narrow_gap(const std::string& adapt) {
  fsim::Simulation sim(fs::parse_scenario(narrow_gap_scenario(adapt), "narrow.yaml"));
  ColumnRun out;
  bool was_in_column = false;
  while (sim.status() == fsim::Status::running) {
    sim.step();
    const auto tick = sim.formation_tick();
    if (!tick) continue;
    const double x = sim.robots()[0].state.x;
    if (was_in_column && !tick->in_column && out.column_left_s < 0.0)
      out.column_left_s = sim.time_s();
    if (out.column_left_s >= 0.0 && out.back_in_formation_s < 0.0 && tick->in_formation)
      out.back_in_formation_s = sim.time_s();
    was_in_column = tick->in_column;
    if (x < 12.5 || x > 15.5) continue;
    ++out.gap_ticks;
    out.gap_ticks_in_column += tick->in_column ? 1 : 0;
    out.gap_ticks_in_formation += tick->in_formation ? 1 : 0;
  }
  for (std::size_t i = 1; i < sim.robots().size(); ++i)
    out.end_x_rearmost_m = std::min(out.end_x_rearmost_m, sim.robots()[i].state.x);
  out.metrics = sim.metrics();
  return out;
}

}  // namespace

TEST(FormationAdapt, ColumnPassesAGapOnlyALineFitsAndReformsAfterIt) {
  const ColumnRun run = run_through_narrow_gap(kColumn);
  const fsim::Metrics& m = run.metrics;
  ASSERT_TRUE(m.formation && m.formation->column_time_s && m.formation->column_error_max_m);
  std::printf(
      "column: in column %d of %d gap ticks, column time %.2f s, left the line at %.2f s, "
      "in formation again at %.2f s, worst column error %.3f m, clearance %.3f m\n",
      run.gap_ticks_in_column, run.gap_ticks, *m.formation->column_time_s, run.column_left_s,
      run.back_in_formation_s, *m.formation->column_error_max_m,
      m.safety.min_obstacle_clearance_m.value_or(-1.0));
  EXPECT_EQ(m.safety.obstacle_collisions, 0);
  EXPECT_EQ(m.formation->collisions, 0);
  ASSERT_GT(run.gap_ticks, 100);
  EXPECT_EQ(run.gap_ticks_in_column, run.gap_ticks);  // in line all the way through
  EXPECT_GT(*m.formation->column_time_s, 10.0);
  EXPECT_GE(*m.formation->adapted_time_s, *m.formation->column_time_s);
  // Everyone got through: the rearmost follower is past the gap at the end.
  EXPECT_GT(run.end_x_rearmost_m, 17.0);
  // Back to a regular polygon (the 5 % rule) soon after the line dissolved.
  ASSERT_GT(run.column_left_s, 0.0);
  ASSERT_GT(run.back_in_formation_s, 0.0);
  EXPECT_LT(run.back_in_formation_s - run.column_left_s, 20.0);
  EXPECT_TRUE(m.formation->time_to_formation_s);
}

TEST(FormationAdapt, ShrinkAloneIsNeverInFormationInTheNarrowGapAndPassesCloserToTheBlocks) {
  // Measured (seed 3): the smallest square is pushed through by the obstacle field without a
  // collision, but squeezed out of shape all the way (in formation at no gap tick) and closer to
  // the blocks than the line.
  const ColumnRun shrink = run_through_narrow_gap(kShrink),
                  column = run_through_narrow_gap(kColumn);
  const fsim::Metrics& m = shrink.metrics;
  const double shrink_clearance = m.safety.min_obstacle_clearance_m.value_or(-1.0);
  const double column_clearance = column.metrics.safety.min_obstacle_clearance_m.value_or(-1.0);
  std::printf(
      "shrink in the narrow gap: obstacle collisions %d, robot collisions %d, in formation "
      "%d of %d gap ticks, clearance %.3f m (column %.3f m)\n",
      m.safety.obstacle_collisions, m.formation->collisions, shrink.gap_ticks_in_formation,
      shrink.gap_ticks, shrink_clearance, column_clearance);
  EXPECT_FALSE(m.formation->column_time_s);  // no column keys without the mode
  EXPECT_EQ(shrink.gap_ticks_in_column, 0);
  ASSERT_GT(shrink.gap_ticks, 100);
  EXPECT_LT(shrink.gap_ticks_in_formation, shrink.gap_ticks / 10);
  EXPECT_LT(shrink_clearance, column_clearance);
}

TEST(FormationAdapt, ColumnGivesTheSameRunOnOneAndTwoThreads) {
  const fs::Scenario sc = fs::parse_scenario(narrow_gap_scenario(kColumn), "narrow.yaml");
  const auto in_line = [](const fsim::Simulation& sim) {
    EXPECT_GT(sim.metrics().formation->column_time_s.value_or(0.0), 0.0);
  };
  const std::string one = ft::run_bytes(sc, 1, in_line), two = ft::run_bytes(sc, 2, in_line);
  EXPECT_FALSE(one.empty());
  EXPECT_EQ(one, two);
}

TEST(FormationAdapt, ColumnValidationNamesTheKeys) {
  EXPECT_EQ(problems(narrow_gap_scenario(kColumn)), "");
  // Two 0.2 m bodies and body_margin 0.1 m need 0.5 m between robots in line.
  EXPECT_NE(problems(narrow_gap_scenario("  adapt: {mode: column, column_spacing: 0.4}\n"))
                .find("formation.adapt.column_spacing"),
            std::string::npos);
  EXPECT_NE(problems(narrow_gap_scenario("  adapt: {mode: column, column_hold: -1}\n"))
                .find("formation.adapt.column_hold"),
            std::string::npos);
}

// formation.csv gains the column `mode` with formation.adapt, and only then: the shape in force
// at every log tick. In the narrow gap with mode column the rows in line add up to the metrics'
// column_time_s (to a log period at the entry and at the exit), and the modes follow the run:
// `polygon` before the gap, `column` through it, `shrunk` while the polygon regrows from
// min_radius after the line, `polygon` again. Without adapt the header is the plain one.
TEST(FormationAdapt, FormationCsvHasTheModeInForceOnlyWithAdapt) {
  const fs::Scenario sc = fs::parse_scenario(narrow_gap_scenario(kColumn), "narrow.yaml");
  const std::filesystem::path dir = ft::fresh_dir("adapt_mode");
  const ft::TestRun run = ft::run_quiet(sc, dir);
  std::istringstream csv(ft::read_file(dir / "formation.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line,
            "t,radius_error_rms_m,radius_error_max_m,spacing_error_max_m,min_robot_distance_m,"
            "in_formation,mode");
  std::map<std::string, int> rows;
  std::string first, last_mode;
  int changes = 0;
  while (std::getline(csv, line)) {
    const std::string mode = line.substr(line.rfind(',') + 1);
    if (first.empty()) first = mode;
    if (!last_mode.empty() && mode != last_mode) ++changes;
    last_mode = mode;
    ++rows[mode];
  }
  EXPECT_EQ(first, "polygon");
  EXPECT_GT(rows["shrunk"], 0);
  EXPECT_EQ(rows.size(), 3u);  // polygon, shrunk, column and nothing else
  EXPECT_GE(changes, 3);       // polygon -> column -> shrunk -> polygon
  const double column_s = run.metrics["formation"]["column_time_s"].get<double>();
  EXPECT_NEAR(rows["column"] * sc.dt.log, column_s, 2.0 * sc.dt.log);

  fs::Scenario plain = sc;
  plain.formation.adapt.mode = ff::AdaptMode::off;
  plain.duration = 1.0;
  const std::filesystem::path plain_dir = ft::fresh_dir("adapt_mode_off");
  ft::run_quiet(plain, plain_dir);
  std::istringstream plain_csv(ft::read_file(plain_dir / "formation.csv"));
  std::getline(plain_csv, line);
  EXPECT_EQ(line,
            "t,radius_error_rms_m,radius_error_max_m,spacing_error_max_m,min_robot_distance_m,"
            "in_formation");
}
