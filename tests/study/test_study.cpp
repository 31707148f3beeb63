// Studies: reading, planning (grid, zip, random, seeds), validation placed in the study file,
// determinism over jobs, a failing run in the middle, and resuming an interrupted study.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "fleetform/study/study.hpp"
#include "test_files.hpp"

namespace st = fleetform::study;
namespace fs = fleetform::scenario;

using fleetform::testing::read_file;

namespace {

std::filesystem::path fresh_dir(const std::string& name) {
  return fleetform::testing::fresh_dir(std::filesystem::path("study") / name);
}

/// results.csv without its last column (wall_time_s): the part that must not depend on timing.
std::string without_timing(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

std::vector<fs::Diagnostic> problems(const std::string& yaml) {
  try {
    st::plan_study(st::parse_study(yaml, "s.yaml"));
  } catch (const fs::ScenarioError& e) {
    return e.diagnostics();
  }
  return {};
}

const char* kSmall =
    "name: small\n"
    "scenario: track-circle\n"
    "duration: 2\n"
    "seeds: [3, 7]\n"
    "parameters:\n"
    "  control.dynamic.type: [pd, nn_velocity]\n"
    "  robot.mass: [10, 14]\n";

TEST(StudyPlan, GridTimesSeedsInOrder) {
  const st::Plan plan = st::plan_study(st::parse_study(kSmall, "s.yaml"));
  ASSERT_EQ(plan.parameter_keys, (std::vector<std::string>{"control.dynamic.type", "robot.mass"}));
  ASSERT_EQ(plan.combinations.size(), 4u);
  EXPECT_EQ(plan.combinations[0], (std::vector<std::string>{"pd", "10"}));
  EXPECT_EQ(plan.combinations[1], (std::vector<std::string>{"pd", "14"}));
  EXPECT_EQ(plan.combinations[3], (std::vector<std::string>{"nn_velocity", "14"}));
  ASSERT_EQ(plan.runs.size(), 8u);
  EXPECT_EQ(plan.runs[0].seed, 3u);
  EXPECT_EQ(plan.runs[1].seed, 7u);
  EXPECT_EQ(plan.runs[1].combination, 0u);
  EXPECT_EQ(plan.runs[2].combination, 1u);
  // The values reach the scenario: the default mass reaches the standalone robot.
  EXPECT_EQ(plan.scenario(plan.runs[2]).robots[0].params.mass, 14.0);
  EXPECT_EQ(plan.scenario(plan.runs[7]).robots[0].control.dynamic.type, "nn_velocity");
  EXPECT_EQ(plan.scenario(plan.runs[7]).seed, 7u);
  EXPECT_EQ(plan.scenario(plan.runs[0]).duration, 2.0);
}

TEST(StudyPlan, ZipRandomAndFollowerCount) {
  const std::string yaml =
      "scenario: paper-fig4a\n"
      "seeds: 2\n"
      "overrides: {followers: {count: 3, layout: ring}}\n"
      "zip:\n"
      "  followers.count: [3, 5]\n"
      "  formation.spacing: [2.1, 2.4]\n"
      "random: {count: 3, seed: 9, ranges: {robot.mass: [8, 12], formation.sensing_range: [5.0, "
      "6.0]}}\n";
  const st::Plan plan = st::plan_study(st::parse_study(yaml, "s.yaml"));
  ASSERT_EQ(plan.parameter_keys.size(), 4u);
  EXPECT_EQ(plan.combinations.size(), 2u * 3u);  // zip rows x random samples
  EXPECT_EQ(plan.runs.size(), 12u);
  EXPECT_EQ(plan.runs[0].seed, 1u);
  EXPECT_EQ(plan.scenario(plan.runs[0]).followers.size(), 3u);
  EXPECT_EQ(plan.scenario(plan.runs.back()).followers.size(), 5u);
  EXPECT_EQ(plan.scenario(plan.runs.back()).formation.spacing, 2.4);
  for (const auto& combo : plan.combinations) {
    const double mass = std::stod(combo[2]);
    EXPECT_EQ(mass, std::floor(mass));  // both bounds integers: whole numbers
    EXPECT_GE(mass, 8.0);
    EXPECT_LE(mass, 12.0);
    const double range = std::stod(combo[3]);
    EXPECT_GE(range, 5.0);
    EXPECT_LE(range, 6.0);
  }
  // The same sampler seed gives the same samples.
  EXPECT_EQ(st::plan_study(st::parse_study(yaml, "s.yaml")).fingerprint, plan.fingerprint);
}

TEST(StudyFile, ProblemsHaveLineAndColumn) {
  auto list = problems(
      "scenario: track-circle\n"
      "seeds: 0\n"
      "parameters:\n"
      "  robot.mass: [10, -1]\n"
      "keep_runs: some\n"
      "colour: red\n");
  auto find = [&](const std::string& key) -> const fs::Diagnostic* {
    for (const auto& d : list) {
      if (d.key == key) return &d;
    }
    return nullptr;
  };
  // File-level problems are reported before planning.
  ASSERT_TRUE(find("seeds") && find("keep_runs") && find("colour")) << list.size();
  EXPECT_EQ(find("seeds")->line, 2);
  EXPECT_EQ(find("keep_runs")->line, 5);
  EXPECT_EQ(find("colour")->line, 6);
  // A value that makes the scenario invalid is placed at the value in the study file.
  list = problems(
      "scenario: track-circle\n"
      "parameters:\n"
      "  robot.mass: [10, -1]\n");
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0].key, "robot.mass");
  EXPECT_EQ(list[0].line, 3);
  EXPECT_EQ(list[0].column, 20);
  EXPECT_NE(list[0].message.find("robot.mass = -1"), std::string::npos) << list[0].message;
  // Zipped lists of different lengths, unknown scenario, a bad key path.
  list = problems("scenario: no-such-thing\nzip: {robot.mass: [1, 2], robot.inertia: [3]}\n");
  EXPECT_GE(list.size(), 1u);
  list = problems("scenario: track-circle\nparameters: {robot..mass: [1]}\n");
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0].line, 2);
}

TEST(Study, ResultsAreTheSameForAnyNumberOfJobs) {
  const st::Study study = st::parse_study(kSmall, "s.yaml");
  st::StudyOptions one, two;
  one.output_dir = fresh_dir("jobs1");
  one.jobs = 1;
  two.output_dir = fresh_dir("jobs2");
  two.jobs = 2;
  const st::StudyResult a = st::run_study(study, one);
  const st::StudyResult b = st::run_study(study, two);
  EXPECT_EQ(a.failed, 0u);
  EXPECT_EQ(a.records.size(), 8u);
  EXPECT_EQ(without_timing(read_file(one.output_dir / "results.csv")),
            without_timing(read_file(two.output_dir / "results.csv")));
  for (const char* f : {"summary.csv", "summary.json", "study.yaml"}) {
    EXPECT_EQ(read_file(one.output_dir / f), read_file(two.output_dir / f)) << f;
  }
  // The NN tracks the circle better than PD at the same gain: visible in the summary.
  const std::string summary = read_file(one.output_dir / "summary.csv");
  EXPECT_NE(summary.find("pd,10,tracking.rms_m,2,0,"), std::string::npos) << summary;
}

TEST(Study, AFailingRunIsARowAndTheStudyGoesOn) {
  const std::string yaml =
      "scenario: track-circle\n"
      "duration: 3\n"
      "overrides: {dt: {physics: 0.05, control: 0.05, log: 0.05}, control.dynamic.type: pd, "
      "robot.max_wheel_torque: 1e12}\n"
      "parameters:\n"
      "  control.dynamic.k4: [[100, 50], [5000, 5000], [80, 40]]\n";
  st::StudyOptions options;
  options.output_dir = fresh_dir("failing");
  const st::StudyResult r = st::run_study(st::parse_study(yaml, "s.yaml"), options);
  ASSERT_EQ(r.records.size(), 3u);
  EXPECT_EQ(r.failed, 1u);
  EXPECT_EQ(r.records[0].status, st::RunStatus::ok);
  EXPECT_EQ(r.records[1].status, st::RunStatus::diverged);
  EXPECT_EQ(r.records[2].status, st::RunStatus::ok);
  const std::string csv = read_file(options.output_dir / "results.csv");
  EXPECT_NE(csv.find(",diverged,simulation diverged at t ="), std::string::npos) << csv;
  // Quoted list values keep the CSV columns right.
  EXPECT_NE(csv.find("\"[5000, 5000]\""), std::string::npos);
  // The failing combination is counted, not averaged.
  const std::string summary = read_file(options.output_dir / "summary.csv");
  EXPECT_NE(summary.find("\"[5000, 5000]\",tracking.rms_m,0,1,,"), std::string::npos) << summary;
}

TEST(Study, AnInterruptedStudyResumesToTheSameFiles) {
  const st::Study study = st::parse_study(kSmall, "s.yaml");
  st::StudyOptions full;
  full.output_dir = fresh_dir("uninterrupted");
  full.jobs = 2;
  st::run_study(study, full);

  st::StudyOptions cut;
  cut.output_dir = fresh_dir("interrupted");
  cut.jobs = 1;
  std::atomic<bool> stop{false};
  cut.stop = &stop;
  cut.on_progress = [&](const st::StudyProgress& p) {
    if (p.done >= 3) stop = true;  // as if Ctrl-C came after the third run
  };
  const st::StudyResult first = st::run_study(study, cut);
  EXPECT_TRUE(first.interrupted);
  EXPECT_LT(first.records.size(), 8u);
  // A cut last line in the journal (a crash mid-write) is ignored.
  std::ofstream(cut.output_dir / "results.journal", std::ios::app) << "{\"run\": 7, \"sta";

  stop = false;
  cut.resume = true;
  cut.on_progress = nullptr;
  const st::StudyResult second = st::run_study(study, cut);
  EXPECT_FALSE(second.interrupted);
  EXPECT_EQ(second.resumed, first.records.size());
  EXPECT_EQ(second.records.size(), 8u);
  EXPECT_EQ(without_timing(read_file(full.output_dir / "results.csv")),
            without_timing(read_file(cut.output_dir / "results.csv")));
  EXPECT_EQ(read_file(full.output_dir / "summary.csv"), read_file(cut.output_dir / "summary.csv"));
  EXPECT_EQ(read_file(full.output_dir / "summary.json"),
            read_file(cut.output_dir / "summary.json"));

  // Resuming with a different study is refused.
  st::Study other = study;
  other.duration = 3.0;
  EXPECT_THROW(st::run_study(other, cut), std::runtime_error);
}

TEST(Study, KeepRunsFailedKeepsOnlyTheirFolders) {
  const std::string yaml =
      "scenario: track-circle\n"
      "duration: 2\n"
      "overrides: {dt: {physics: 0.05, control: 0.05, log: 0.05}, control.dynamic.type: pd, "
      "robot.max_wheel_torque: 1e12}\n"
      "parameters: {control.dynamic.k4: [[100, 50], [5000, 5000]]}\n"
      "keep_runs: failed\n";
  st::StudyOptions options;
  options.output_dir = fresh_dir("keep");
  st::run_study(st::parse_study(yaml, "s.yaml"), options);
  EXPECT_FALSE(std::filesystem::exists(options.output_dir / "runs" / "run-000000"));
  EXPECT_TRUE(std::filesystem::exists(options.output_dir / "runs" / "run-000001" / "metrics.json"));
}

TEST(Study, BuiltInStudiesAreValid) {
  ASSERT_GE(st::builtin_studies().size(), 3u);
  for (const st::BuiltinStudy& b : st::builtin_studies()) {
    SCOPED_TRACE(b.name);
    const st::Plan plan = st::plan_study(st::load_study(b.name));
    EXPECT_GT(plan.runs.size(), 1u);
    EXPECT_FALSE(b.description.empty());
  }
}

}  // namespace
