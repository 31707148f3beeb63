// The simulation as a library: stepping in memory, observers, typed metrics, user controllers, and
// the run folder staying byte-identical to the files written before the engine became a library.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "fleetform/fleetform.hpp"
#include "sim_fixture.hpp"

namespace fs = fleetform::scenario;
namespace fsim = fleetform::sim;
namespace fc = fleetform::control;
namespace ft = fleetform::testing;
using fleetform::Vec2;

namespace {

fs::Scenario builtin(const std::string& name) {
  return fs::parse_scenario(fs::find_builtin(name)->yaml, name);
}

/// Counts every callback and checks their order.
class CountingObserver final : public fsim::Observer {
 public:
  void on_start(const fsim::Simulation& sim) override {
    EXPECT_EQ(starts, 0);
    EXPECT_EQ(sim.tick(), 0);
    ++starts;
  }
  void on_log(const fsim::Simulation& sim) override {
    EXPECT_EQ(starts, 1);
    EXPECT_TRUE(sim.is_log_tick());
    log_times.push_back(sim.time_s());
  }
  void on_tick(const fsim::Simulation&) override { ++ticks; }
  void on_finish(const fsim::Simulation&, fsim::Status status) override {
    ++finishes;
    last_status = status;
  }
  int starts = 0, ticks = 0, finishes = 0;
  std::vector<double> log_times;
  fsim::Status last_status = fsim::Status::running;
};

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  return cells;
}

std::uint64_t fnv1a(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

TEST(Library, SteppingInMemoryWritesNothing) {
  const auto dir = ft::fresh_dir("library-in-memory");
  const auto cwd = std::filesystem::current_path();
  std::filesystem::current_path(dir);
  {
    fsim::Simulation sim(builtin("paper-fig5a"));
    EXPECT_EQ(sim.status(), fsim::Status::running);
    EXPECT_EQ(sim.run(), fsim::Status::finished);
    EXPECT_NEAR(sim.time_s(), sim.scenario().duration, 1e-9);
  }
  std::filesystem::current_path(cwd);
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(Library, StepAdvanceToAndRunKeepOneTimeLine) {
  fs::Scenario sc = builtin("paper-fig4a");
  sc.duration = 3.0;
  fsim::Simulation sim(sc);
  CountingObserver counter;
  sim.add_observer(counter);
  EXPECT_EQ(sim.time_s(), 0.0);
  EXPECT_EQ(sim.step(), fsim::Status::running);
  EXPECT_NEAR(sim.time_s(), sc.dt.control, 1e-12);
  EXPECT_EQ(sim.advance_to(1.0), fsim::Status::running);
  EXPECT_NEAR(sim.time_s(), 1.0, 1e-9);
  EXPECT_EQ(sim.advance_to(0.5), fsim::Status::running);  // the past: nothing to do
  EXPECT_NEAR(sim.time_s(), 1.0, 1e-9);
  EXPECT_THROW(sim.advance_to(std::nan("")), std::invalid_argument);
  EXPECT_THROW(sim.add_observer(counter), std::logic_error);  // already stepping
  EXPECT_EQ(sim.advance_to(100.0), fsim::Status::finished);   // capped at the duration
  EXPECT_NEAR(sim.time_s(), 3.0, 1e-9);
  EXPECT_EQ(sim.step(), fsim::Status::finished);  // stays finished

  const long long ticks = std::llround(sc.duration / sc.dt.control);
  const long long logs = std::llround(sc.duration / sc.dt.log) + 1;  // t = 0 included
  EXPECT_EQ(counter.starts, 1);
  EXPECT_EQ(counter.ticks, ticks);
  EXPECT_EQ(static_cast<long long>(counter.log_times.size()), logs);
  EXPECT_EQ(counter.finishes, 1);
  EXPECT_EQ(counter.last_status, fsim::Status::finished);
  EXPECT_EQ(counter.log_times.front(), 0.0);
  EXPECT_NEAR(counter.log_times.back(), 3.0, 1e-9);
}

TEST(Library, ViewsAndMetricsAreWhatTheRunFolderHolds) {
  fs::Scenario sc = builtin("paper-fig6");
  sc.duration = 4.0;
  const auto dir = ft::fresh_dir("library-views");
  fsim::Simulation sim(sc);
  fsim::RunFolderWriter writer(dir);
  sim.add_observer(writer);
  ASSERT_EQ(sim.run(), fsim::Status::finished);

  // metrics.json is exactly metrics_json(), and the typed metrics say the same.
  EXPECT_EQ(ft::read_file(dir / "metrics.json"), sim.metrics_json());
  const fsim::Metrics m = sim.metrics();
  const auto json = nlohmann::json::parse(sim.metrics_json());
  EXPECT_EQ(json["scenario"], m.scenario);
  EXPECT_DOUBLE_EQ(json["sim_time_s"].get<double>(), m.sim_time_s);
  ASSERT_TRUE(m.formation && m.slam);
  EXPECT_EQ(json["formation"]["followers"].get<int>(), m.formation->followers);
  EXPECT_DOUBLE_EQ(json["slam"]["nees_mean"].get<double>(), m.slam->nees_mean);
  EXPECT_EQ(json["slam"]["association"], "known");

  // The last rows of robots.csv are the views at the end.
  const std::vector<fsim::RobotView>& robots = sim.robots();
  std::ifstream csv(dir / "robots.csv");
  std::string line, header;
  std::getline(csv, header);
  std::vector<std::string> lines;
  while (std::getline(csv, line)) lines.push_back(line);
  ASSERT_GE(lines.size(), robots.size());
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const auto cells = split_csv_line(lines[lines.size() - robots.size() + i]);
    ASSERT_EQ(cells.size(), 14u);
    EXPECT_EQ(cells[2], fleetform::to_string(robots[i].role));
    EXPECT_NEAR(std::stod(cells[3]), robots[i].state.x, 1e-6);
    EXPECT_NEAR(std::stod(cells[4]), robots[i].state.y, 1e-6);
    EXPECT_NEAR(std::stod(cells[10]), robots[i].desired_point.x(), 1e-6);
    EXPECT_NEAR(std::stod(cells[12]), robots[i].torques.x(), 1e-6);
  }
  // The leader carries its EKF estimate, near the truth; nobody else has one.
  EXPECT_TRUE(robots[0].has_estimate);
  EXPECT_LT(std::hypot(robots[0].estimate.x() - robots[0].state.x,
                       robots[0].estimate.y() - robots[0].state.y),
            0.2);
  EXPECT_GT(robots[0].estimate_covariance(0, 0), 0.0);
  for (std::size_t i = 1; i < robots.size(); ++i) EXPECT_FALSE(robots[i].has_estimate);
  ASSERT_NE(sim.slam(), nullptr);
  EXPECT_GT(sim.slam()->landmark_count(), 0);
  EXPECT_EQ(sim.true_landmarks().size(), 30u);
}

TEST(Library, ScenarioBuiltInCodeGetsTheFileChecks) {
  fs::Scenario sc = builtin("paper-fig5a");
  sc.robot.mass = -1.0;
  sc.followers[1].start.x() = std::nan("");
  sc.followers[2].control.dynamic.params["k4"] = fc::vec2_value(0.0, 1.0);
  sc.world.obstacles.push_back({Vec2(1.0, std::nan("")), 0.5});
  const std::vector<fs::Diagnostic> problems = fs::validate(sc);
  std::map<std::string, std::string> by_key;
  for (const fs::Diagnostic& d : problems) by_key[d.key] = d.message;
  EXPECT_TRUE(by_key.count("robot.mass"));
  EXPECT_TRUE(by_key.count("followers[1].start"));
  EXPECT_TRUE(by_key.count("followers[2].control.dynamic.k4"));
  EXPECT_TRUE(by_key.count("world.obstacles[0].center"));
  try {
    fsim::Simulation sim(sc);
    FAIL() << "expected ScenarioError";
  } catch (const fs::ScenarioError& e) {
    EXPECT_EQ(e.diagnostics().size(), problems.size());
  }
  EXPECT_TRUE(fs::validate(builtin("paper-fig5a")).empty());
}

/// A user controller: PD on the velocity error with its own gain key, counting its calls.
class CountingPd final : public fc::DynamicController {
 public:
  CountingPd(double gain, const fc::ControllerModel& model, int* calls)
      : gain_(gain),
        b_inv_(fleetform::model::input_matrix_inverse(model.wheel_radius, model.half_track)),
        calls_(calls) {}
  fc::ControlOutput compute(const fc::ControlInput& in) override {
    if (calls_) ++*calls_;
    const Vec2 e = in.command.velocity - Vec2(in.state.v, in.state.omega);
    fc::ControlOutput out;
    out.wheel_torques = b_inv_ * (gain_ * e);
    return out;
  }

 private:
  double gain_;
  fleetform::Mat2 b_inv_;
  int* calls_;
};

TEST(Library, UserControllerNamedInAScenarioFile) {
  static const bool registered = [] {
    fc::register_controller(
        "test_counting_pd",
        [](const fc::ControllerParams& p, const fc::ControllerModel& model, std::uint64_t) {
          return std::make_unique<CountingPd>(fc::number_param(p, "gain"), model, nullptr);
        },
        {{"gain", 80.0}},
        [](const fc::ControllerParams& p, fleetform::ConfigErrors& errors) {
          fleetform::require(errors, fc::number_param(p, "gain") > 0.0, "gain", "must be > 0");
        });
    return true;
  }();
  ASSERT_TRUE(registered);
  std::string yaml = fs::find_builtin("track-circle")->yaml;
  const std::string from = "dynamic: {type: nn_velocity}";
  ASSERT_NE(yaml.find(from), std::string::npos);
  yaml.replace(yaml.find(from), from.size(), "dynamic: {type: test_counting_pd, gain: 90.0}");
  const fs::Scenario sc = fs::parse_scenario(yaml, "user.yaml");
  EXPECT_EQ(sc.robots[0].control.dynamic.type, "test_counting_pd");
  EXPECT_EQ(fc::number_param(sc.robots[0].control.dynamic.params, "gain"), 90.0);
  // The resolved scenario names it and its key, and reads back the same.
  const std::string resolved = fs::to_yaml(sc);
  EXPECT_NE(resolved.find("gain: 90.0"), std::string::npos);
  EXPECT_EQ(fs::to_yaml(fs::parse_scenario(resolved, "again.yaml")), resolved);
  fsim::Simulation sim(sc);
  EXPECT_EQ(sim.robots()[0].controller, "test_counting_pd");
  EXPECT_EQ(sim.run(), fsim::Status::finished);
  EXPECT_LT(sim.metrics().tracking.rms_second_half_m, 0.2);

  // Its own keys are checked where they are written.
  std::string bad = yaml;
  bad.replace(bad.find("gain: 90.0"), 10, "gian: -1.0");
  const auto problems = fs::check_scenario(bad, "bad.yaml");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].message.find("did you mean 'gain'"), std::string::npos)
      << problems[0].to_string();
  EXPECT_GT(problems[0].line, 0);
}

TEST(Library, SetControllerReplacesOneRobotsController) {
  fs::Scenario sc = builtin("track-circle");
  sc.duration = 2.0;
  fsim::Simulation reference(sc);
  reference.run();
  fsim::Simulation sim(sc);
  int calls = 0;
  sim.set_controller(0, std::make_unique<CountingPd>(200.0, fc::ControllerModel{}, &calls),
                     "my_pd");
  EXPECT_EQ(sim.robots()[0].controller, "my_pd");
  EXPECT_FALSE(sim.robots()[0].weight_norms.has_value());
  sim.run();
  EXPECT_EQ(calls, std::llround(sc.duration / sc.dt.control));  // every tick after t = 0
  EXPECT_NE(sim.metrics_json(), reference.metrics_json());
  EXPECT_THROW(
      sim.set_controller(7, std::make_unique<CountingPd>(1.0, fc::ControllerModel{}, nullptr)),
      std::invalid_argument);
  EXPECT_THROW(sim.set_controller(0, nullptr), std::invalid_argument);
  fsim::Simulation virtual_leader(builtin("virtual-leader"));
  EXPECT_THROW(virtual_leader.set_controller(
                   0, std::make_unique<CountingPd>(1.0, fc::ControllerModel{}, nullptr)),
               std::invalid_argument);
}

TEST(Library, RequestStopEndsWithStoppedAndItsReason) {
  fsim::Simulation sim(builtin("square"));
  CountingObserver counter;
  sim.add_observer(counter);
  sim.advance_to(1.0);
  sim.request_stop("user asked");
  EXPECT_EQ(sim.step(), fsim::Status::stopped);
  EXPECT_EQ(sim.stop_reason(), "user asked");
  EXPECT_NEAR(sim.time_s(), 1.0, 1e-9);
  EXPECT_EQ(counter.finishes, 1);
  EXPECT_EQ(counter.last_status, fsim::Status::stopped);
}

TEST(Library, SameScenarioTwiceGivesTheSameMetrics) {
  fs::Scenario sc = builtin("paper-fig5b");
  sc.duration = 5.0;
  fsim::Simulation a(sc), b(sc);
  a.run();
  b.run();
  fsim::Metrics ma = a.metrics(), mb = b.metrics();
  ma.wall_time_s = mb.wall_time_s = 0.0;
  EXPECT_EQ(fsim::to_json(ma), fsim::to_json(mb));
}

using GoldenFiles =
    std::map<std::string, std::map<std::string, std::pair<std::size_t, std::string>>>;

GoldenFiles read_golden(const std::string& file) {
  std::ifstream golden(std::filesystem::path(FLEETFORM_SOURCE_DIR) / "tests/sim" / file);
  EXPECT_TRUE(golden) << file;
  GoldenFiles expected;
  std::string line;
  while (std::getline(golden, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    std::string scenario, name, hash;
    std::size_t size = 0;
    in >> scenario >> name >> size >> hash;
    expected[scenario][name] = {size, hash};
  }
  return expected;
}

/// Size and FNV-1a of every file of the run folders of the recorded built-ins (5 s; fleet-1000:
/// 1 s), metrics.json without its wall_time_s line; scenario.yaml aside.
GoldenFiles record_builtins(const GoldenFiles& names, bool batched_plant) {
  GoldenFiles got;
  for (const fs::BuiltinScenario& b : fs::builtin_scenarios()) {
    if (!names.count(b.name)) continue;
    fs::Scenario sc = builtin(b.name);
    sc.duration = b.name == "fleet-1000" ? 1.0 : 5.0;
    const auto dir = ft::fresh_dir((batched_plant ? "golden-batched-" : "golden-scalar-") + b.name);
    fsim::SimulationOptions options;
    options.batched_plant = batched_plant;
    ft::run_quiet(sc, dir, options);
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      const std::string name = entry.path().filename().string();
      if (name == "scenario.yaml") continue;
      std::string bytes = ft::read_file(entry.path());
      if (name == "metrics.json") {
        std::istringstream in(bytes);
        std::string kept, l;
        while (std::getline(in, l)) {
          if (l.find("wall_time_s") == std::string::npos) kept += l + "\n";
        }
        bytes = kept;
      }
      char hex[17];
      std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a(bytes)));
      got[b.name][name] = {bytes.size(), hex};
    }
  }
  return got;
}

void expect_same_files(const GoldenFiles& expected, const GoldenFiles& got) {
  for (const auto& [scenario, files] : expected) {
    SCOPED_TRACE(scenario);
    ASSERT_TRUE(got.count(scenario)) << "not built in any more";
    for (const auto& [name, file] : got.at(scenario)) {
      ASSERT_TRUE(files.count(name)) << name << " is new";
      EXPECT_EQ(file.first, files.at(name).first) << name;
      EXPECT_EQ(file.second, files.at(name).second) << name;
    }
    EXPECT_EQ(got.at(scenario).size(), files.size());
  }
}

// The recordings are the bytes GCC's build writes. Clang (the sanitizer build) generates other
// floating-point code in places and differs in the last bits of some outputs, so the comparison
// is made by the GCC Release build of the suite; every other test (thread counts, SIMD levels,
// determinism) runs under both compilers.
#if defined(__clang__) || !defined(__GNUC__)
constexpr bool kRecordingCompiler = false;
#else
constexpr bool kRecordingCompiler = true;
#endif

// With the scalar plant (the reference), the run folder of every built-in is byte for byte what
// the program wrote before the engine became a library (scenario.yaml aside: it now lists only
// the chosen controller's keys; metrics.json since gained its safety block).
TEST(Library, ScalarPlantRunFoldersMatchTheRecordedOutputsOfEveryBuiltIn) {
  if (!kRecordingCompiler) GTEST_SKIP() << "the golden outputs are the bytes of GCC's build";
  const GoldenFiles expected = read_golden("golden_outputs.txt");
  ASSERT_EQ(expected.size(), 13u);  // scenarios added since have no recording
  expect_same_files(expected, record_builtins(expected, /*batched_plant=*/false));
}

// The default (batched) plant's run folders, recorded when it became the default: a change to
// what a default run writes shows up here. FLEETFORM_RECORD_GOLDEN=<file> rewrites the record
// instead (after a deliberate change; say why in the commit).
TEST(Library, BatchedPlantRunFoldersMatchTheirRecording) {
  if (!kRecordingCompiler) GTEST_SKIP() << "the golden outputs are the bytes of GCC's build";
  const GoldenFiles names = read_golden("golden_outputs.txt");
  const GoldenFiles got = record_builtins(names, /*batched_plant=*/true);
  if (const char* out = std::getenv("FLEETFORM_RECORD_GOLDEN")) {
    std::ofstream file(out);
    file
        << "# fleetform run NAME --duration D (5 s; fleet-1000: 1 s) with the batched plant: size\n"
           "# and FNV-1a 64 of every output file (metrics.json without its wall_time_s line).\n";
    for (const auto& [scenario, files] : got) {
      for (const auto& [name, f] : files) {
        file << scenario << ' ' << name << ' ' << f.first << ' ' << f.second << '\n';
      }
    }
    GTEST_SKIP() << "recorded into " << out;
  }
  expect_same_files(read_golden("golden_outputs_batched.txt"), got);
}

}  // namespace
